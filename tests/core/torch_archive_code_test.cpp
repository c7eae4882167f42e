// Issue 23 (fuzzing): the shape check that TorchScript source in a checkpoint or encoder file passes before
// LibTorch's parser sees it. The accepted texts are the shapes rvinav's OutputArchive writers emit (copied
// from models/encoders-v1.pt, models/cwp-v1.pt and training checkpoints); the refused ones are what a
// crafted file could carry instead, starting with the class constant that crashed LibTorch's parser.
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "core/torch_archive_code.h"

using namespace rvinav;

namespace {

const std::string kHead = "class Module(Module):\n  __parameters__ = []\n  __buffers__ = []\n";

std::string problem_of_body(const std::string& body) { return torch_archive_code_problem(kHead + body); }

}  // namespace

TEST(TorchArchiveCode, EveryShapeRvinavsWritersEmitIsAccepted) {
  EXPECT_EQ(torch_archive_code_problem(kHead), "");
  EXPECT_EQ(torch_archive_code_problem("class Module(Module):\n  __parameters__ = [\"weight\", \"bias\", ]\n"
                                       "  __buffers__ = [\"neighbour_mask\", ]\n  weight : Tensor\n  bias : Tensor\n"),
            "");
  EXPECT_EQ(problem_of_body("  format : int\n  file_kind : str\n  rgb : __torch__.___torch_mangle_0.Module\n"
                            "  meta : str\n  lr : float\n  amsgrad : bool\n  betas : Tuple[float, float]\n"),
            "");
  EXPECT_EQ(problem_of_body("  __annotations__ = []\n  __annotations__[\"0\"] = __torch__.___torch_mangle_24.Module\n"
                            "  __annotations__[\"policy.isr.query/weight\"] = Tensor\n  __annotations__[\"step\"] = str\n"),
            "");
  EXPECT_EQ(problem_of_body("  root : __torch__.Module\n  sizes : List[Tuple[int, int]]\n"), "");
}

TEST(TorchArchiveCode, WhatACraftedFileCouldCarryInsteadIsRefusedNamingTheLine) {
  // The crash's shape: a class constant (LibTorch's parseClassConstant) with and without an annotation.
  EXPECT_EQ(problem_of_body("  meta : str\n  meta = 123\n"), "line 5: not of the form ident : Type");
  EXPECT_EQ(problem_of_body("  x : Final[int] = 3\n"), "line 4: not of the form ident : Type");
  EXPECT_EQ(problem_of_body("  __constants__ = [\"x\", ]\n"), "line 4: attribute name '__constants__' is reserved");
  EXPECT_EQ(problem_of_body("  def forward(self):\n    return 1\n"), "line 4: attribute name 'def' is reserved");
  EXPECT_EQ(problem_of_body("  class : int\n"), "line 4: attribute name 'class' is reserved");
  EXPECT_EQ(problem_of_body("  x : Tensor \n"), "line 4: not of the form ident : Type");
  EXPECT_EQ(problem_of_body("  x : Optional[Tensor]\n"), "line 4: not of the form ident : Type");
  EXPECT_EQ(problem_of_body("  x : List[List[List[List[List[int]]]]]\n"), "line 4: not of the form ident : Type");
  EXPECT_EQ(problem_of_body("  x : __torch__.___torch_mangle_.Module\n"), "line 4: not of the form ident : Type");
  EXPECT_EQ(problem_of_body("  x : __torch__.os.Module\n"), "line 4: not of the form ident : Type");
  EXPECT_EQ(problem_of_body("  __annotations__[\"a\\\"b\"] = Tensor\n"),
            "line 4: not of the form __annotations__[\"key\"] = Type");
  EXPECT_EQ(problem_of_body("  __annotations__[\"\"] = Tensor\n"), "line 4: not of the form __annotations__[\"key\"] = Type");
  EXPECT_EQ(problem_of_body(std::string("  x : Ten\0sor\n", 14)), "line 4: not of the form ident : Type");
  EXPECT_EQ(problem_of_body("\n"), "line 4: not an indented attribute declaration");
  EXPECT_EQ(problem_of_body("  x : " + std::string(2000, 'T') + "\n"), "line 4: longer than 1024 characters");

  EXPECT_EQ(torch_archive_code_problem(""), "does not end with a newline");
  EXPECT_EQ(torch_archive_code_problem(kHead.substr(0, kHead.size() - 1)), "does not end with a newline");
  EXPECT_EQ(torch_archive_code_problem("class Module(Module)?\n  __parameters__ = []\n  __buffers__ = []\n"),
            "line 1: not 'class Module(Module):'");
  EXPECT_EQ(torch_archive_code_problem("class Module(Module):\n  __parameters__ = [\"w\"]\n  __buffers__ = []\n"),
            "line 2: not '__parameters__ = [\"name\", ...]'");
  EXPECT_EQ(torch_archive_code_problem("class Module(Module):\n  __parameters__ = []\n  __buffers__ = [] + x\n"),
            "line 3: not '__buffers__ = [\"name\", ...]'");
  EXPECT_EQ(torch_archive_code_problem("class Module(Module):\n  __parameters__ = []\n"),
            "fewer lines than a module declaration");
  EXPECT_EQ(torch_archive_code_problem(kHead + kHead), "line 4: not an indented attribute declaration");
}
