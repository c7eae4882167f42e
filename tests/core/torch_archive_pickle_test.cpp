// Issue 23 (fuzzing): the opcode walk that the pickles of a checkpoint or encoder file pass before LibTorch's
// Unpickler runs them. Accepted: what LibTorch's Pickler writes (every .pt file of this project's experiments
// passes, see docs/RELIABILITY.md); refused: lengths and memo ids the entry cannot back, other opcodes.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/torch_archive_pickle.h"

using namespace rvinav;

namespace {

std::string p(const std::string& body) { return std::string("\x80\x02", 2) + body + "."; }

}  // namespace

TEST(TorchArchivePickle, WhatLibTorchsPicklerWritesIsAccepted) {
  // Python's pickle.dumps(({"a": [1, 300, 70000, 1.5, 2**40, True, False, None], "b": OrderedDict(k="shared")},
  // ("shared", "y"), ("z",), (), "é", ["shared", "shared"]), protocol=2): the opcodes LibTorch's Pickler
  // shares with it (MARK, dicts, lists, tuples, ints, floats, LONG1, bools, None, GLOBAL + REDUCE, memo).
  const std::string python(
      "\x80\x02\x28\x7d\x71\x00\x28\x58\x01\x00\x00\x00\x61\x71\x01\x5d\x71\x02\x28\x4b\x01\x4d\x2c\x01\x4a\x70\x11\x01"
      "\x00\x47\x3f\xf8\x00\x00\x00\x00\x00\x00\x8a\x06\x00\x00\x00\x00\x00\x01\x88\x89\x4e\x65\x58\x01\x00\x00\x00\x62"
      "\x71\x03\x63\x63\x6f\x6c\x6c\x65\x63\x74\x69\x6f\x6e\x73\x0a\x4f\x72\x64\x65\x72\x65\x64\x44\x69\x63\x74\x0a\x71"
      "\x04\x29\x52\x71\x05\x58\x01\x00\x00\x00\x6b\x71\x06\x58\x06\x00\x00\x00\x73\x68\x61\x72\x65\x64\x71\x07\x73\x75"
      "\x68\x07\x58\x01\x00\x00\x00\x79\x71\x08\x86\x71\x09\x58\x01\x00\x00\x00\x7a\x71\x0a\x85\x71\x0b\x29\x58\x02\x00"
      "\x00\x00\xc3\xa9\x71\x0c\x5d\x71\x0d\x28\x68\x07\x68\x07\x65\x74\x71\x0e\x2e",
      159);
  EXPECT_EQ(torch_archive_pickle_problem(python), "");
  // A tensor as LibTorch writes it, in a dict, beside a module object: _rebuild_tensor_v2 over the persistent
  // id ("storage", torch.FloatStorage, "0", "cpu", 4), then LONG_BINPUT / LONG_BINGET, NEWOBJ, BUILD, TUPLE3
  // (made with Python's pickletools-checked opcodes).
  const std::string tensor(
      "\x80\x02\x63\x74\x6f\x72\x63\x68\x2e\x5f\x75\x74\x69\x6c\x73\x0a\x5f\x72\x65\x62\x75\x69\x6c\x64\x5f\x74\x65\x6e"
      "\x73\x6f\x72\x5f\x76\x32\x0a\x71\x00\x28\x28\x58\x07\x00\x00\x00\x73\x74\x6f\x72\x61\x67\x65\x71\x01\x63\x74\x6f"
      "\x72\x63\x68\x0a\x46\x6c\x6f\x61\x74\x53\x74\x6f\x72\x61\x67\x65\x0a\x71\x02\x58\x01\x00\x00\x00\x30\x71\x03\x58"
      "\x03\x00\x00\x00\x63\x70\x75\x71\x04\x4b\x04\x74\x71\x05\x51\x71\x06\x4b\x00\x4b\x02\x4b\x02\x86\x71\x07\x4b\x02"
      "\x4b\x01\x86\x71\x08\x89\x63\x63\x6f\x6c\x6c\x65\x63\x74\x69\x6f\x6e\x73\x0a\x4f\x72\x64\x65\x72\x65\x64\x44\x69"
      "\x63\x74\x0a\x71\x09\x29\x52\x71\x0a\x74\x71\x0b\x52\x71\x0c\x7d\x72\x0d\x00\x00\x00\x28\x58\x01\x00\x00\x00\x77"
      "\x71\x0e\x6a\x0c\x00\x00\x00\x75\x63\x5f\x5f\x74\x6f\x72\x63\x68\x5f\x5f\x0a\x4d\x6f\x64\x75\x6c\x65\x0a\x71\x0f"
      "\x29\x81\x71\x10\x68\x0d\x62\x87\x2e",
      205);
  std::vector<TorchStorageRef> storages;
  EXPECT_EQ(torch_archive_pickle_problem(tensor, &storages), "");
  ASSERT_EQ(storages.size(), 1u);
  EXPECT_EQ(storages[0].key, "0");
  EXPECT_EQ(storages[0].numel, 4u);
  EXPECT_EQ(storages[0].element_bytes, 4);
  // BINUNICODE content is bytes: LibTorch writes non-UTF-8 strings (e.g. RNG states) this way.
  EXPECT_EQ(torch_archive_pickle_problem(p(std::string("X\x02\x00\x00\x00\xff\xfe", 7))), "");
}

TEST(TorchArchivePickle, LengthsIdsAndOpcodesTheEntryCannotBackAreRefusedNamingTheByte) {
  EXPECT_EQ(torch_archive_pickle_problem(""), "not a protocol-2 pickle (LibTorch writes PROTO 2 first)");
  EXPECT_EQ(torch_archive_pickle_problem(std::string("\x80\x04).", 4)), "not a protocol-2 pickle (LibTorch writes PROTO 2 first)");
  EXPECT_EQ(torch_archive_pickle_problem(std::string("\x80\x02)", 3)), "no STOP at the end");
  EXPECT_EQ(torch_archive_pickle_problem(p(")") + ")"), "byte 3: 1 bytes after STOP");
  EXPECT_EQ(torch_archive_pickle_problem(p(std::string("X\xff\xff\xff\x7f", 5))),
            "byte 2: BINUNICODE of 2147483647 bytes, 1 left");
  EXPECT_EQ(torch_archive_pickle_problem(std::string("\x80\x02X\x01\x00", 5)), "byte 2: truncated BINUNICODE length");
  EXPECT_EQ(torch_archive_pickle_problem(p(std::string(")r\xff\xff\xff\x7f", 6))), "byte 3: memo id 2147483647 where 0 comes next");
  EXPECT_EQ(torch_archive_pickle_problem(p(std::string(")q\x01", 3))), "byte 3: memo id 1 where 0 comes next");
  EXPECT_EQ(torch_archive_pickle_problem(p(std::string("h\x00", 2))), "byte 2: memo id 0 not put yet");
  EXPECT_EQ(torch_archive_pickle_problem(p(std::string("j\x00\x00\x00\x01", 5))), "byte 2: memo id 16777216 not put yet");
  EXPECT_EQ(torch_archive_pickle_problem(p("t")), "byte 2: 0x74 without a MARK");
  EXPECT_EQ(torch_archive_pickle_problem(p(std::string(1001, '('))), "byte 1002: more than 1000 open MARKs");
  EXPECT_EQ(torch_archive_pickle_problem(p(std::string("\x8a\x09", 2) + std::string(9, '\0'))), "byte 2: LONG1 of 9 bytes");
  EXPECT_EQ(torch_archive_pickle_problem(p("G\x01")), "byte 2: truncated 0x47 argument");
  EXPECT_EQ(torch_archive_pickle_problem(p("cos\nsystem")), "byte 2: GLOBAL name unterminated or too long");
  EXPECT_EQ(torch_archive_pickle_problem(p("cos \nsystem\n")), "byte 2: GLOBAL name with a non-printable byte");
  EXPECT_EQ(torch_archive_pickle_problem(p("c" + std::string(300, 'a') + "\nb\n")), "byte 2: GLOBAL name unterminated or too long");
  // What the stack cannot hold: an object built from nothing, a persistent id that names no storage.
  EXPECT_EQ(torch_archive_pickle_problem(p(")R")), "byte 3: 0x52 with too few values");
  EXPECT_EQ(torch_archive_pickle_problem(std::string("\x80\x02.", 3)), "byte 2: STOP with nothing to return");
  EXPECT_EQ(torch_archive_pickle_problem(p("(K\x01K\x02tQ")), "byte 8: persistent id that is not (\"storage\", type, key, location, numel)");
  EXPECT_EQ(torch_archive_pickle_problem(p(std::string("(X\x07\x00\x00\x00storagecos\nsystem\nX\x01\x00\x00\x00" "0X\x03\x00\x00\x00" "cpuK\x04tQ", 42))),
            "byte 43: storage of unknown type os.system");
  // Opcodes LibTorch's Pickler never writes: string INST / OBJ / PERSID forms, protocol 4 framing.
  EXPECT_EQ(torch_archive_pickle_problem(p("S'a'\n")), "byte 2: opcode 0x53 that LibTorch's Pickler does not write");
  EXPECT_EQ(torch_archive_pickle_problem(p(std::string("\x95\x00\x00\x00\x00\x00\x00\x00\x00", 9))),
            "byte 2: opcode 0x95 that LibTorch's Pickler does not write");
}
