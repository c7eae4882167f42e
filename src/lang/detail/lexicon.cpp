#include "lang/detail/lexicon.h"

#include <algorithm>
#include <sstream>

namespace rvinav::lang_detail {
namespace {

std::vector<std::string> split(const char* words) {
  std::istringstream in(words);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// DESIGN §8's rooms and regions plus common synonyms, singular and plural.
const char* kScenes =
    "room rooms bedroom bedrooms bathroom bathrooms kitchen kitchens hall halls hallway hallways corridor "
    "corridors stairs stair steps step staircase staircases stairway stairways stairwell stairwells landing "
    "landings doorway doorways archway archways entryway entryways entry entries patio patios balcony "
    "balconies porch porches closet closets lobby lobbies foyer foyers house houses area areas office offices "
    "den dens library libraries gym gyms garage garages basement basements attic attics loft lofts deck "
    "decks terrace terraces yard yards backyard garden gardens lounge lounges pantry pantries laundry "
    "nursery playroom mudroom workshop studio spa sauna theater theatre auditorium courtyard pool pools "
    "lawn driveway sidewalk walkway walkways path paths pathway pathways passage passages passageway "
    "passageways aisle aisles gallery vestibule mezzanine veranda verandah sunroom kitchenette cellar suite "
    "suites wing upstairs downstairs entrance entrances exit exits opening openings threshold alcove alcoves "
    "nook restroom restrooms washroom bath baths outdoors space spaces "
    "ballroom arcade chapel church classroom cafeteria breezeway atrium rotunda "
    "intersection intersections homes home building buildings "
    "level levels storeroom conservatory greenhouse shed barn "
    "apartment apartments walk-in gazebo";

// Objects: the mpcat40 categories and their synonyms (DESIGN §4, §8), singular and plural.
const char* kLandmarks =
    "wall walls floor floors chair chairs armchair armchairs recliner recliners door doors table tables desk "
    "desks picture pictures painting paintings photo photos photograph photographs portrait portraits "
    "artwork artworks art poster posters print prints frame frames tapestry cabinet cabinets cupboard "
    "cupboards cushion cushions pillow pillows window windows sofa sofas couch couches loveseat loveseats "
    "love-seat love-seats sectional bed beds crib curtain curtains drapes chest chests drawers dresser "
    "dressers nightstand nightstands plant plants flower flowers tree trees planter planters sink sinks "
    "basin ceiling ceilings toilet toilets stool stools barstool barstools towel towels mirror mirrors tv "
    "tvs television televisions monitor monitors screen screens shower showers column columns pillar "
    "pillars bathtub bathtubs tub tubs jacuzzi counter counters countertop countertops island islands bar "
    "bars fireplace fireplaces mantle mantel hearth lamp lamps light lights chandelier chandeliers sconce "
    "sconces beam beams railing railings banister banisters rail rails guardrail handrail shelf shelves "
    "bookshelf bookshelves bookcase bookcases rack racks blinds blind shade shades treadmill treadmills "
    "bike bikes equipment machine machines seat seats seating ottoman ottomans bench benches pew pews board "
    "boards whiteboard panel panels furniture appliance appliances fridge fridges refrigerator "
    "refrigerators stove stoves oven ovens microwave microwaves dishwasher dishwashers washer washers dryer "
    "dryers clothes vase vases statue statues sculpture sculptures rug rugs carpet carpets mat mats doormat "
    "runner piano pianos clock clocks vanity vanities wardrobe wardrobes armoire fountain "
    "fountains gate gates fence post posts arch arches partition divider barrier rope ropes "
    "sign signs thermostat switch switches fan fans vent heater radiator extinguisher guitar drum drums "
    "hammock locker lockers console buffet sideboard grill trashcan trash basket baskets box "
    "boxes pot pots candle candles book books computer computers phone faucet tile tiles counter-top "
    "ladder platform stage podium altar display cooler freezer tub-shower bust figure figurines horse "
    "animal elephant deer dog globe lantern mannequin suit armor skeleton head-board headboard footboard "
    "coat coats shoes bag bags luggage ping-pong pool-table foosball billiards stall stalls "
    "planters bushes bush hedge grass rock rocks stone stones boulder pond glass-door "
    "glass-doors doorframe door-frame mosaic mural banner flag flags welcome-mat speaker "
    "speakers stereo lamp-post pole poles easel chaise trunk bin bins cart desk-chair counter-stools";

// Motion verbs (DESIGN §8): base forms; every inflection is generated below.
const char* kMotionVerbs =
    "walk go exit enter pass stop wait turn take make hang climb descend ascend continue proceed head move "
    "leave cross follow veer bear step stand stay reach approach arrive travel navigate run jog circle curve "
    "loop rotate spin pivot return backtrack halt pause face keep come get round remain";

// Forms the rules would miss (irregular, doubled consonants); "left" (of leave) is orientation in R2R.
const char* kMotionExtra =
    "went gone goes going took taken taking made making hung came coming got gotten getting ran running "
    "stood standing stopped stopping stepping stepped stepps exited exiting entered entering passed "
    "passing kept keeping spun spinning travelled travelling traveled traveling veering bore borne "
    "circling curving facing leaving arriving approaching continuing moving rotating navigating u-turn "
    "u-turns headed heading heads jogging halted halting paused pausing reached reaching crosses crossing "
    "crossed followed following waited waiting walked walking walks";

// Direction words (DESIGN §8). "around" is only orientation after turning verbs (handled in the rules).
const char* kOrientations =
    "left right straight forward forwards ahead back backward backwards degrees degree clockwise "
    "counterclockwise counter-clockwise anticlockwise anti-clockwise sideways 90-degree 180-degree "
    "45-degree 360-degree 90-degrees 180-degrees leftmost rightmost lefthand righthand left-hand right-hand "
    "straight-ahead";

// Relational and quantity nouns: take the component of their "of" phrase ("top of the stairs" -> scene).
const char* kRelational =
    "top bottom end ends middle center centre side sides edge edges front rear foot head corner corners "
    "set sets flight flights pair row rows couple series bunch line group part section length base "
    "entrance-way half rest interior inside outside";

// Nouns that name neither an object nor a region.
const char* kAbstract =
    "way ways time times direction directions turn turns you yourself feet foot inches meters metres yards "
    "lot bit distance one ones few couple spot point place position destination location level goal "
    "instructions instruction sure left-turn right-turn halfway minute second-floor thing things view "
    "other others kind type color colour shape pattern design style number";

const char* kDeterminers =
    "the a an this that these those your his her their its my our another each every both all some any no "
    "either neither which whichever whatever";
const char* kPrepositions =
    "to into in on at by near past through toward towards from of up down across along around behind "
    "beside besides between under over onto off inside outside with without beyond before after until till "
    "via within against opposite above below underneath beneath next upon unto thru throughout amid among "
    "alongside like than out about per except beside near-by nearby for as infront";
const char* kConjunctions = "and or but then so once when while if because whereupon nor yet whilst";
const char* kPronouns =
    "you it i we they he she them him me us yourself itself there here which who whom what where whoever "
    "whatever anything something everything nothing one ones";
const char* kAux =
    "will be is are was were been being am should can could would may might must shall do does did done "
    "have has had having 'll ll 're re 've ve 'd d s t let lets let's not don't dont won't";
const char* kNumbers =
    "one two three four five six seven eight nine ten eleven twelve fifteen twenty thirty forty forty-five "
    "fifty sixty seventy eighty ninety hundred half quarter a-hundred-and-eighty";
const char* kOrdinals =
    "first second third fourth fifth sixth seventh eighth ninth tenth last next final 1st 2nd 3rd 4th 5th "
    "6th 7th 8th 9th 10th";
// Adverbs and verbs with no place in the five components.
const char* kAdvOther =
    "just slightly immediately directly again only very almost still also even now soon quickly slowly "
    "carefully then finally completely all-the-way halfway further farther fully partially approximately "
    "about roughly right-away away somewhat well too really ever never always already once twice";
const char* kVerbOther =
    "see sees seeing saw seen find finds found look looks looking looked notice notices reach-out locate "
    "located locating lead leads leading led open opens opened close closes closed finish finishes "
    "finished begin begins start starts started starting need needs want wants use using used say says "
    "said hear is marked labeled labelled covered hanging sitting lined made-of built-in be become "
    "becomes stand-by appears appear";
// Describing words that modify nouns (colours, materials, sizes, shapes).
const char* kAdjectives =
    "white black gray grey brown red blue green yellow orange purple pink beige tan silver gold golden "
    "wooden wood glass marble metal metallic stone brick tile tiled leather wicker iron steel concrete "
    "carpeted hardwood granite velvet large small big little huge giant tall short long narrow wide open "
    "closed double single main other same empty round circular square rectangular oval curved spiral "
    "arched striped checkered floral patterned framed potted colorful colourful dark light bright new "
    "old modern antique fancy ornate grand master great tiny massive several many few far near nearest "
    "closest farthest furthest adjacent opposite immediate upper lower outdoor indoor exterior interior "
    "sliding swinging rocking spiral-shaped decorative glass-paned frosted mirrored abstract sharp slight";
// -ing / noun words that form room and furniture compounds ("dining room", "living room", "sitting area").
const char* kModifiers =
    "dining dinning living sitting laundry family guest master powder utility exercise workout game "
    "billiard pool coffee end kitchen bathroom bedroom dressing changing waiting meeting conference "
    "reading washing wine tv television entertainment storage fitness music play powder-room half ping "
    "pong ping-pong breakfast computer massage locker boiler media rec recreation";

void add_inflections(const std::string& b, std::unordered_set<std::string>& out) {
  out.insert(b);
  const char last = b.back();
  const bool sib = last == 's' || last == 'x' || (b.size() > 1 && (b.substr(b.size() - 2) == "ch" || b.substr(b.size() - 2) == "sh"));
  out.insert(b + (sib || last == 'o' ? "es" : "s"));
  if (last == 'e') {
    out.insert(b + "d");
    out.insert(b.substr(0, b.size() - 1) + "ing");
  } else {
    out.insert(b + "ed");
    out.insert(b + "ing");
  }
}

int edit_distance(const std::string& a, const std::string& b, int cap) {
  // Damerau (optimal string alignment) distance, stopping early once every cell exceeds cap.
  const int n = static_cast<int>(a.size()), m = static_cast<int>(b.size());
  if (std::abs(n - m) > cap) return cap + 1;
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (int i = 0; i <= n; ++i) d[i][0] = i;
  for (int j = 0; j <= m; ++j) d[0][j] = j;
  for (int i = 1; i <= n; ++i) {
    int row_min = cap + 1;
    for (int j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      row_min = std::min(row_min, d[i][j]);
    }
    if (row_min > cap) return cap + 1;
  }
  return d[n][m];
}

}  // namespace

const Lexicon& Lexicon::get() {
  static const Lexicon lex;
  return lex;
}

Lexicon::Lexicon() {
  for (auto& w : split(kAbstract)) nouns_[w] = Component::kOther;
  for (auto& w : split(kLandmarks)) nouns_[w] = Component::kLandmark;
  for (auto& w : split(kScenes)) nouns_[w] = Component::kScene;  // scene beats landmark (§8)
  for (auto& w : split(kMotionVerbs)) add_inflections(w, motion_);
  for (auto& w : split(kMotionExtra)) motion_.insert(w);
  motion_.erase("left");
  motion_.erase("lefts");
  for (auto& w : split(kOrientations)) orientation_.insert(w);
  for (auto& w : split(kRelational)) relational_.insert(w);
  auto add = [&](const char* list, WordClass c) {
    for (auto& w : split(list)) closed_.emplace(w, c);
  };
  // Earlier lists win where a word is in two ("one": number before pronoun, "that": determiner).
  add(kNumbers, WordClass::kNum);
  add(kOrdinals, WordClass::kOrdinal);
  add(kDeterminers, WordClass::kDet);
  add(kConjunctions, WordClass::kConj);
  add(kPrepositions, WordClass::kPrep);
  add(kPronouns, WordClass::kPron);
  add(kAux, WordClass::kAux);
  add(kAdvOther, WordClass::kAdvOther);
  add(kVerbOther, WordClass::kVerbOther);
  add(kAdjectives, WordClass::kAdjective);
  add(kModifiers, WordClass::kModifier);
  for (const auto& [w, c] : nouns_)
    if (w.size() >= 4 && w.find('-') == std::string::npos) targets_.push_back(w);
  for (const auto& w : motion_)
    if (w.size() >= 4) targets_.push_back(w);
  for (const auto& w : orientation_)
    if (w.size() >= 4 && w.find('-') == std::string::npos) targets_.push_back(w);
  for (const auto& [w, c] : closed_)
    if (w.size() >= 4 && (c == WordClass::kAdjective || c == WordClass::kModifier || c == WordClass::kPrep ||
                          c == WordClass::kOrdinal || c == WordClass::kNum))
      targets_.push_back(w);
  std::sort(targets_.begin(), targets_.end());
  targets_.erase(std::unique(targets_.begin(), targets_.end()), targets_.end());
}

std::optional<Component> Lexicon::noun(const std::string& w) const {
  auto it = nouns_.find(w);
  if (it == nouns_.end()) return std::nullopt;
  return it->second;
}

WordClass Lexicon::word_class(const std::string& w) const {
  auto it = closed_.find(w);
  return it == closed_.end() ? WordClass::kNone : it->second;
}

bool Lexicon::number(const std::string& w) const {
  if (!w.empty() && std::all_of(w.begin(), w.end(), [](char c) { return c >= '0' && c <= '9'; })) return true;
  return word_class(w) == WordClass::kNum;
}

bool Lexicon::known(const std::string& w) const {
  return nouns_.count(w) || motion_.count(w) || orientation_.count(w) || relational_.count(w) ||
         closed_.count(w) || number(w);
}

std::optional<std::string> Lexicon::correct(const std::string& w) const {
  if (w.size() < 4) return std::nullopt;
  const int cap = w.size() >= 7 ? 2 : 1;
  std::optional<std::string> best;
  int best_d = cap + 1;
  for (const auto& t : targets_) {
    const int d = edit_distance(w, t, cap);
    if (d < best_d) {  // ties keep the alphabetically first: deterministic
      best_d = d;
      best = t;
    }
  }
  return best;
}

}  // namespace rvinav::lang_detail
