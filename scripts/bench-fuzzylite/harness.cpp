// Times fuzzylite on a controller given as FLL, on the same 64 inputs as
// tests/benches/eval.rs, and prints its outputs for comparison with ours.
// usage: harness FILE.fll LO HI
#include <fl/Headers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: harness FILE.fll LO HI\n");
        return 64;
    }
    std::ifstream in(argv[1]);
    std::stringstream text;
    text << in.rdbuf();
    fl::Engine* engine = fl::FllImporter().fromString(text.str());
    const double lo = std::atof(argv[2]), hi = std::atof(argv[3]);
    fl::InputVariable* a = engine->getInputVariable(0);
    fl::InputVariable* b = engine->getInputVariable(1);
    fl::OutputVariable* out = engine->getOutputVariable(0);
    std::vector<std::pair<double, double>> points;
    for (int i = 0; i < 64; ++i) {
        const double t = i / 64.0;
        points.emplace_back(lo + (hi - lo) * t, lo + (hi - lo) * std::fmod(t * 7.3, 1.0));
    }
    for (const auto& p : points) {
        a->setValue(p.first);
        b->setValue(p.second);
        engine->process();
        std::printf("output %.17g %.17g %.17g\n", p.first, p.second, out->getValue());
    }
    std::vector<double> runs;
    for (int run = 0; run < 15; ++run) {
        const auto start = std::chrono::steady_clock::now();
        const int rounds = 100;
        double sink = 0;
        for (int r = 0; r < rounds; ++r) {
            for (const auto& p : points) {
                a->setValue(p.first);
                b->setValue(p.second);
                engine->process();
                sink += out->getValue();
            }
        }
        const auto ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
        runs.push_back(ns / (rounds * points.size()));
        if (sink == 12345.678) std::printf("!\n");
    }
    std::sort(runs.begin(), runs.end());
    std::printf("median_ns_per_eval %.1f\n", runs[runs.size() / 2]);
    delete engine;
    return 0;
}
