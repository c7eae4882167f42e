#include "lang/corpus_report.h"

#include <time.h>

#include <chrono>

#include "core/error.h"
#include "core/json_io.h"
#include "core/progress.h"

namespace rvinav {
namespace {
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
}  // namespace

Json CorpusReport::to_json() const {
  Json j;
  j["instructions"] = instructions;
  j["tokens"] = tokens;
  j["sentences"] = sentences;
  j["sentences_linked"] = sentences_linked;
  j["linked_share"] = linked_share();
  j["errors"] = errors;
  j["seconds"] = seconds;
  j["instructions_per_second"] = per_second();
  j["cpu_seconds"] = cpu_seconds;
  j["instructions_per_cpu_second"] = per_cpu_second();
  Json dist = Json::object();
  for (int c = 0; c < kNumComponents; ++c) dist[std::string(component_name(static_cast<Component>(c)))] = share(static_cast<Component>(c));
  j["label_share"] = dist;
  j["error_messages"] = error_messages;
  return j;
}

std::vector<std::string> read_r2r_instructions(const std::string& path) {
  const auto j = read_json(path);
  if (!j.is_array()) fail(path, "", "", "must be a JSON list of {instructions: [...]}");
  std::vector<std::string> out;
  for (size_t r = 0; r < j.size(); ++r) {
    const auto& rec = j[r];
    const std::string where_rec = "record " + std::to_string(r);
    if (!rec.is_object() || !rec.contains("instructions") || !rec["instructions"].is_array())
      fail(path, where_rec, "instructions", "missing or not a list");
    for (size_t i = 0; i < rec["instructions"].size(); ++i) {
      const auto& s = rec["instructions"][i];
      if (!s.is_string()) fail(path, where_rec, "instructions[" + std::to_string(i) + "]", "not a string");
      out.push_back(s.get<std::string>());
    }
  }
  return out;
}

CorpusReport decouple_corpus(const std::vector<std::string>& instructions, Decoupler& decoupler, bool show_progress) {
  CorpusReport rep;
  Progress progress("decouple", static_cast<int64_t>(instructions.size()), "instr");
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = thread_cpu_seconds();
  for (const auto& text : instructions) {
    try {
      const Decoupled d = decoupler.decouple(text);
      if (d.components.size() != d.tokens.size())
        fail("", text.substr(0, 40), "components", "count differs from the token count");
      rep.tokens += static_cast<int64_t>(d.tokens.size());
      for (Component c : d.components) ++rep.counts[static_cast<int>(c)];
      rep.sentences += d.sentences;
      rep.sentences_linked += d.sentences_linked;
    } catch (const std::exception& e) {
      ++rep.errors;
      if (rep.error_messages.size() < 10) rep.error_messages.push_back(e.what());
    }
    ++rep.instructions;
    if (show_progress) progress.tick();
  }
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rep.cpu_seconds = thread_cpu_seconds() - c0;
  if (show_progress) progress.finish();
  return rep;
}

std::string format_decoupled(const Decoupled& d, bool color) {
  // landmark green, scene blue, action red, orientation yellow, other plain
  static const char* kColor[kNumComponents] = {"\033[32m", "\033[34m", "\033[31m", "\033[33m", ""};
  std::string s;
  for (size_t i = 0; i < d.tokens.size(); ++i) {
    if (i) s.push_back(' ');
    const int c = static_cast<int>(d.components[i]);
    if (color && c != static_cast<int>(Component::kOther)) s += kColor[c];
    s += d.tokens[i];
    s.push_back('/');
    s += component_name(d.components[i]);
    if (color && c != static_cast<int>(Component::kOther)) s += "\033[0m";
  }
  return s;
}

Json decoupled_to_json(const Decoupled& d) {
  Json j;
  j["tokens"] = d.tokens;
  Json comps = Json::array();
  for (Component c : d.components) comps.push_back(std::string(component_name(c)));
  j["components"] = comps;
  j["sentences"] = d.sentences;
  j["sentences_linked"] = d.sentences_linked;
  return j;
}

}  // namespace rvinav
