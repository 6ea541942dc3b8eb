// Reference answers for many cases on every core, with a progress bar for people watching.
#pragma once

#include <atomic>
#include <cstddef>
#include <vector>

#include "check.hpp"

namespace rayform::cases {

/// The reference's answers for `cases`, in order, on every core (TBB `parallel_for`: the
/// reference dominates the cost of a report or a bench run). When `stop` turns true the run
/// ends early and the answers not reached stay default. A progress bar goes to stderr when it
/// is a terminal.
std::vector<reference::Answer> exact_answers(const std::vector<const Case*>& cases, const std::atomic<bool>& stop);

}  // namespace rayform::cases
