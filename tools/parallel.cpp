// Parallel reference answers (TBB) and the progress bar.
#include "parallel.hpp"

#include <tbb/parallel_for.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <thread>

namespace rayform::cases {
namespace {

void progress_bar(std::size_t done, std::size_t total) {
  const std::size_t width = 40, filled = width * done / std::max<std::size_t>(total, 1);
  fmt::print(stderr, "\r[{}{}] {}/{} cases", std::string(filled, '#'), std::string(width - filled, ' '), done,
             total);
  if (done == total) fmt::print(stderr, "\n");
}

}  // namespace

std::vector<reference::Answer> exact_answers(const std::vector<const Case*>& cases, const std::atomic<bool>& stop) {
  std::vector<reference::Answer> answers(cases.size());
  std::atomic<std::size_t> done{0};
  std::thread work([&] {
    tbb::parallel_for(std::size_t(0), cases.size(), [&](std::size_t i) {
      if (stop) return;
      answers[i] = exact_answer(*cases[i]);
      ++done;
    });
  });
  const bool terminal = isatty(STDERR_FILENO);
  while (done < cases.size() && !stop) {
    if (terminal) progress_bar(done, cases.size());
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  work.join();
  if (terminal && !stop) progress_bar(cases.size(), cases.size());
  return answers;
}

}  // namespace rayform::cases
