// The run context: its arena bounds the threads of what runs in it, its interrupter is its
// own, progress reaches only its sink and messages only its logger (silent by default).
#include <gtest/gtest.h>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <csignal>
#include <string>
#include <vector>

#include "mscale/core/error.h"
#include "mscale/core/progress.h"
#include "mscale/core/run_context.h"
#include "support/test_support.h"

using namespace mscale;

TEST(RunContext, TheArenaBoundsTheRunsThreads) {
  for (unsigned threads : {1u, 2u}) {
    const RunContext context(threads);
    EXPECT_EQ(context.threads(), threads);
    std::atomic<int> widest{0};
    const int seen = context.run([&] {
      tbb::parallel_for(0, 1000, [&](int) {
        const int c = tbb::this_task_arena::max_concurrency();
        for (int w = widest.load(); c > w && !widest.compare_exchange_weak(w, c);) {
        }
      });
      return tbb::this_task_arena::max_concurrency();
    });
    EXPECT_EQ(seen, int(threads));
    EXPECT_EQ(widest.load(), int(threads));  // the loop's tasks too, not only the caller
  }
  EXPECT_GE(RunContext(0).threads(), 1u);  // 0: all cores
}

TEST(RunContext, AnInterrupterStopsOnlyItsOwnContextWithTheSignalsExitCode) {
  Interrupter program;
  const RunContext a(1, program), b(1);
  EXPECT_NO_THROW(a.checkInterrupt());
  program.request(SIGTERM);
  EXPECT_TRUE(a.interruptRequested());
  EXPECT_FALSE(b.interruptRequested());
  EXPECT_NO_THROW(b.checkInterrupt());
  try {
    a.checkInterrupt();
    FAIL() << "a requested interrupter must throw";
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.exitCode(), 128 + SIGTERM);
    EXPECT_EQ(e.signal(), SIGTERM);
  }
  program.clear();
  EXPECT_NO_THROW(a.checkInterrupt());
  b.interrupter().request();  // no signal: a failure, exit code 1
  try {
    b.checkInterrupt();
    FAIL() << "a requested interrupter must throw";
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.exitCode(), 1);
  }
}

TEST(RunContext, ProgressReachesTheSinkOnlyAndEndsWithOneFinalReport) {
  std::vector<std::string> reports;
  RunContext context(1);
  context.setProgressSink([&](const ProgressUpdate& u) {
    reports.push_back(u.label + " " + u.unit + " " + std::to_string(u.done) + "/" + std::to_string(u.total) +
                      (u.final ? " final" : ""));
  });
  test::StderrCapture err;
  {
    Progress p(context, "tile", 10, "points");
    for (int i = 0; i < 10; ++i) p.add(1);
    p.finish();
    p.finish();  // once only
  }
  {
    const RunContext silent(1);
    Progress q(silent, "scan", 5, "points");
    q.add(5);
  }
  EXPECT_EQ(err.finish(), "");
  ASSERT_FALSE(reports.empty());
  EXPECT_EQ(reports.back(), "tile points 10/10 final");
  for (size_t i = 0; i + 1 < reports.size(); ++i) EXPECT_EQ(reports[i].find("final"), std::string::npos);
}

TEST(RunContext, TheDefaultLoggerIsSilentAndAGivenOneGetsTheLines) {
  test::StderrCapture err;
  const RunContext silent;
  silent.log("resuming: 3 tiles already finished");
  EXPECT_EQ(err.finish(), "");
  std::vector<std::string> lines;
  RunContext context(1);
  context.setLogger([&](const std::string& m) { lines.push_back(m); });
  context.log("one");
  context.log("two");
  EXPECT_EQ(lines, (std::vector<std::string>{"one", "two"}));
}
