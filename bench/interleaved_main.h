// The main() tail every illum benchmark shares: shared machines are noisy, so by default each
// benchmark runs `repetitions` times with the repetitions of all benchmarks randomly
// interleaved (ratios then compare medians). --benchmark_repetitions given on the command line
// overrides both.
#pragma once

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

namespace illum::bench {

/// The run that stands for a benchmark in a ratio: the median of its repetitions, or its only
/// run when it has no repetitions.
inline bool is_representative(const benchmark::BenchmarkReporter::Run& run) {
    using Run = benchmark::BenchmarkReporter::Run;
    if (run.error_occurred) return false;
    return run.run_type == Run::RT_Aggregate ? run.aggregate_name == "median"
                                             : run.repetitions <= 1;
}

/// The name a benchmark was registered with, without what Google Benchmark appends to it
/// ("illum/sphere16k_512/phong/min_time:2.000/real_time" -> "illum/sphere16k_512/phong").
inline std::string registered_name(const benchmark::BenchmarkReporter::Run& run) {
    std::string name = run.benchmark_name();
    for (const char* suffix :
         {"/min_time", "/iterations", "/repeats", "/manual_time", "/real_time", "_median"}) {
        name = name.substr(0, name.find(suffix));
    }
    return name;
}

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
