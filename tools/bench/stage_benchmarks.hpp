// The per-stage suites (Google Benchmark), registered by registerStageBenchmarks(); the profile
// suites over replay folders by registerProfileBenchmarks().
#pragma once

#include <string>
#include <vector>

namespace pickline::bench {

// Every benchmark registered after this runs exactly `n` iterations (0: Google Benchmark's own
// choice). With a fixed count, two runs that differ only in `n` give the per-iteration cost by
// difference: how tools/bench/aarch64-counts.sh counts instructions under qemu.
void setFixedIterations(int n);

// The configuration file the whole-profile suites take their parameters from (empty: defaults).
void setProfileConfig(const std::string& path);

void registerStageBenchmarks();
// Benchmarks that could not run (a stage failed or refused its input); main exits 1 when any did.
int benchmarkFailures();
// The DNN segmenter on each ONNX model (its card beside it): segment() at the card's input size
// and on a 640x480 frame, and the forward pass alone.
void registerSegmenterBenchmarks(const std::vector<std::string>& models);
// One benchmark per (folder, profile for its crop) pair, over every frame of the folder.
void registerProfileBenchmarks(const std::vector<std::string>& replayDirs);

// Writes each workload and pickline's results on it (DBSCAN labels, skeleton, PCA directions)
// into `dir` as .npy files, for tools/bench/peers.py. False with a message on failure.
bool writeWorkloads(const std::string& dir);

}  // namespace pickline::bench
