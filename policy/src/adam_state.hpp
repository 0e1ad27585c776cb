// Private to policy/src: Adam's state in a checkpoint, entry by entry in parameter order, so that the
// same training writes the same bytes (libtorch's own optimizer archive keys each parameter's state by
// its tensor's address, which differs from run to run).
// Entries: "trainer/adam/count" (parameters), and per parameter i "trainer/adam/<i>/step" (-1: no
// state yet), ".../exp_avg", ".../exp_avg_sq", ".../max_exp_avg_sq" (amsgrad only).
// Usage: write_adam_state(writer, adam);
//        auto install = read_adam_state(reader, adam);  ...  install();  // after every other read
#pragma once

#include <torch/torch.h>

#include <functional>

namespace avln::policy::detail {

class CheckpointWriter;
class CheckpointReader;

void write_adam_state(CheckpointWriter& writer, torch::optim::Adam& adam);

// Reads the state of every parameter of `adam` (or, from checkpoints written before these entries,
// libtorch's "trainer/optimizer" archive) without changing `adam`; the returned action installs it.
// Throws policy::Error naming the file and the entry for a missing entry or a wrong shape.
std::function<void()> read_adam_state(CheckpointReader& reader, torch::optim::Adam& adam);

}  // namespace avln::policy::detail
