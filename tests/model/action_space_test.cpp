// The two action spaces the policies decide in (DESIGN §4, §4a): sizes, names, STOP, and bad names and
// indices refused with an error naming the field.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include <algorithm>

#include "core/error.h"
#include "core/threads.h"
#include "model/action_space.h"
#include "model/torch_threads.h"
#include "test_support.h"

using namespace rvinav;
using namespace rvinav::model;

TEST(ActionSpace, LowLevelIsVlnCesFourActions) {
  auto s = make_action_space("low_level");
  EXPECT_EQ(s->name(), "low_level");
  ASSERT_EQ(s->num_actions(), 4);
  EXPECT_EQ(s->stop_action(), 0);
  EXPECT_EQ(s->action_name(0), "STOP");
  EXPECT_EQ(s->action_name(1), "MOVE_FORWARD");
  EXPECT_EQ(s->action_name(2), "TURN_LEFT");
  EXPECT_EQ(s->action_name(3), "TURN_RIGHT");
  EXPECT_THROW(s->action_name(4), Error);
  EXPECT_THROW(s->action_name(-1), Error);
}

TEST(ActionSpace, WaypointIsStopPlusFiveCandidates) {
  auto s = make_action_space("waypoint");
  EXPECT_EQ(s->name(), "waypoint");
  ASSERT_EQ(s->num_actions(), 1 + kMaxWaypointCandidates);
  EXPECT_EQ(kMaxWaypointCandidates, 5);
  EXPECT_EQ(s->stop_action(), 0);
  EXPECT_EQ(s->action_name(0), "STOP");
  EXPECT_EQ(s->action_name(1), "WAYPOINT_1");
  EXPECT_EQ(s->action_name(5), "WAYPOINT_5");
  EXPECT_THROW(s->action_name(6), Error);
}

TEST(ActionSpace, UnknownNamesAreErrorsNamingTheField) {
  const std::string msg = test::error_of([] { make_action_space("panorama"); });
  EXPECT_NE(msg.find("action_space"), std::string::npos) << msg;
  EXPECT_NE(msg.find("panorama"), std::string::npos) << msg;
}

// One `threads` setting drives LibTorch: apply_torch_threads follows every change of num_threads().
TEST(TorchThreads, LibTorchFollowsTheProcessThreadCount) {
  const int before = num_threads();
  for (int n : {1, 2, 1}) {
    set_num_threads(n);
    apply_torch_threads();
    EXPECT_EQ(torch::get_num_threads(), n);
  }
  set_num_threads(before);
  apply_torch_threads();
  EXPECT_EQ(torch::get_num_threads(), std::max(1, before));
}
