#pragma once
// Forwards the process-wide thread count (core/threads.h) to LibTorch and OpenBLAS, so the model layer
// never oversubscribes the cores other layers also use.
namespace rvinav::model {

// Sets LibTorch intra-op threads to rvinav::num_threads() (every call), inter-op threads once per process
// (LibTorch allows that only before the first parallel region), and OpenBLAS's pool when it is linked.
// The first call also tunes glibc malloc to keep freed tensor memory (see the .cpp).
void apply_torch_threads();

}  // namespace rvinav::model
