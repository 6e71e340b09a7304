// The main() tail every illum benchmark shares: shared machines are noisy, so by default each
// benchmark runs `repetitions` times with the repetitions of all benchmarks randomly
// interleaved (ratios then compare medians). --benchmark_repetitions given on the command line
// overrides both.
#pragma once

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

namespace illum::bench {

inline int run_interleaved(int argc, char** argv, int repetitions,
                           benchmark::BenchmarkReporter* reporter = nullptr) {
    std::vector<char*> args(argv, argv + argc);
    bool has_repetitions = false;
    for (char* a : args) has_repetitions |= std::string(a).rfind("--benchmark_repetitions", 0) == 0;
    std::string repetitions_flag = "--benchmark_repetitions=" + std::to_string(repetitions);
    std::string interleave = "--benchmark_enable_random_interleaving=true";
    if (!has_repetitions) {
        args.push_back(repetitions_flag.data());
        args.push_back(interleave.data());
    }
    argc = static_cast<int>(args.size());
    argv = args.data();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks(reporter);
    benchmark::Shutdown();
    return 0;
}

}  // namespace illum::bench
