#include "synth/detail/referent_names.h"

namespace rvinav::task_detail {

// Other names people use for the same object or room type (words of R2R's train vocabulary). A synonym is
// used only where it picks out exactly the objects (rooms) the scene name does, so articles stay right.
const Names& object_synonyms() {
  static const Names k = {
      {"couch", {"sofa"}}, {"sofa", {"couch"}}, {"armchair", {"arm chair", "chair"}},
      {"office chair", {"desk chair", "chair"}}, {"bar stool", {"stool"}}, {"tv", {"television"}},
      {"tv stand", {"tv console", "tv cabinet"}}, {"monitor", {"computer screen", "computer monitor"}},
      {"fridge", {"refrigerator"}}, {"refrigerator", {"fridge"}}, {"nightstand", {"night stand", "end table"}},
      {"dresser", {"chest of drawers"}}, {"chest of drawers", {"dresser"}}, {"wardrobe", {"armoire"}},
      {"bookshelf", {"bookcase", "book shelf"}}, {"shelves", {"shelving"}},
      {"painting", {"artwork", "picture"}}, {"picture", {"artwork", "framed picture"}},
      {"potted plant", {"plant"}}, {"plant", {"potted plant"}}, {"rug", {"carpet", "area rug"}},
      {"runner", {"rug"}}, {"bath mat", {"mat", "rug"}}, {"bathtub", {"tub"}}, {"tub", {"bathtub"}},
      {"bathroom sink", {"sink"}}, {"kitchen sink", {"sink"}}, {"kitchen island", {"island", "island counter"}},
      {"kitchen counter", {"counter", "countertop"}}, {"counter", {"countertop"}},
      {"dining table", {"table", "dining room table"}}, {"kitchen table", {"table"}},
      {"coffee table", {"table", "low table"}}, {"washing machine", {"washer"}}, {"dryer", {"clothes dryer"}},
      {"exercise bike", {"bike", "exercise machine"}}, {"treadmill", {"exercise machine", "running machine"}},
      {"kitchen cabinets", {"cupboards", "cabinets"}}, {"filing cabinet", {"cabinet"}},
      {"shoe cabinet", {"cabinet"}}, {"sideboard", {"buffet", "cabinet"}}, {"vanity", {"bathroom vanity"}},
      {"pillow", {"throw pillow"}}, {"shower", {"shower stall"}}, {"bench", {"seat"}}};
  return k;
}
const Names& room_synonyms() {
  static const Names k = {
      {"living room", {"lounge", "sitting room", "living area"}}, {"family room", {"den", "family area"}},
      {"bathroom", {"restroom", "washroom"}}, {"hallway", {"hall", "corridor", "passageway"}},
      {"entryway", {"entrance", "foyer", "entry"}}, {"kitchen", {"kitchen area"}},
      {"dining room", {"dining area"}}, {"office", {"study", "home office"}},
      {"laundry room", {"laundry", "utility room"}}};
  return k;
}

// Phrase bank 2's further names for the same referents (words of R2R's train vocabulary where it has them).
const Names& object_synonyms_v2() {
  static const Names k = {
      {"picture", {"photo", "photograph"}}, {"painting", {"art", "piece of art"}},
      {"tv", {"flat screen tv", "tv screen"}}, {"cabinet", {"cupboard"}}, {"kitchen cabinets", {"kitchen cupboards", "cupboards"}},
      {"nightstand", {"night table", "bedside table"}}, {"desk", {"work desk", "writing desk"}},
      {"exercise bike", {"stationary bike"}}, {"kitchen island", {"breakfast bar"}}, {"dining table", {"dinner table"}},
      {"vanity", {"vanity unit"}}, {"bathroom sink", {"wash basin", "basin"}}, {"toilet", {"toilet bowl"}},
      {"armchair", {"easy chair"}}, {"dryer", {"tumble dryer"}}, {"fireplace", {"hearth"}},
      {"bookshelf", {"book case"}}, {"shelves", {"shelving unit"}}, {"sideboard", {"credenza"}},
{"refrigerator", {"fridge freezer"}}, {"fridge", {"fridge freezer"}},
      {"stove", {"cooktop", "range", "cooker", "hob"}}, {"washing machine", {"laundry machine"}},
      {"couch", {"settee"}}, {"sofa", {"settee"}}, {"plant", {"houseplant"}}, {"potted plant", {"houseplant"}},
      {"painting", {"canvas", "art"}}, {"tv stand", {"media console"}},
      {"towel", {"hand towel"}},
      {"dresser", {"bureau"}}, {"chest of drawers", {"bureau"}}, {"exercise bike", {"spin bike"}},
      {"filing cabinet", {"file cabinet"}}, {"shoe cabinet", {"shoe rack"}}, {"monitor", {"display"}},
      {"shower", {"shower cubicle"}}, {"bench", {"bench seat"}},
      {"mirror", {"wall mirror"}}, {"lamp", {"light"}}, {"cushion", {"throw cushion"}},
      {"bathtub", {"bath tub"}}, {"tub", {"bath tub"}}, {"coffee table", {"cocktail table"}},
      {"bar stool", {"counter stool"}}, {"kitchen table", {"breakfast table"}},
      // windows, doors and wall fixtures (fixture_landmarks.h)
      {"curtains", {"drapes"}}, {"blinds", {"window blinds", "shades"}}, {"radiator", {"heater"}},
      {"clock", {"wall clock"}}, {"bulletin board", {"cork board", "notice board", "pin board"}},
      {"coat rack", {"coat hooks"}}, {"wall shelf", {"floating shelf"}}, {"wall light", {"sconce", "wall lamp"}}};
  return k;
}
const Names& room_synonyms_v2() {
  static const Names k = {
      {"living room", {"great room"}}, {"family room", {"rec room"}},
      {"bathroom", {"bath room"}}, {"hallway", {"walkway", "passage"}}, {"entryway", {"mudroom", "vestibule", "entrance hall"}},
      {"kitchen", {"cooking area"}}, {"dining room", {"eating area"}}, {"office", {"work room"}},
      {"closet", {"storage room", "storage closet"}}, {"laundry room", {"laundry area"}},
      {"bedroom", {"sleeping area"}}};
  return k;
}

}  // namespace rvinav::task_detail
