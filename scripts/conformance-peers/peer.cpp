// Evaluates a controller given as FLL with fuzzylite 6 (Debian's libfuzzylite) on every row of
// a CSV of inputs and prints a CSV of its outputs, with 17 significant digits.
// usage: peer FILE.fll INPUTS.csv [MACHEPS [TIMED]]
// The CSV header names the engine's input variables in order; NaN prints as `nan`.
// MACHEPS sets fuzzylite::macheps (default 1e-6: fuzzylite's own tolerance in comparisons).
// TIMED (scripts/bench-fuzzylite): then evaluate every row again in 15 timed runs of at least
// TIMED evaluations each, and print `median_ns_per_eval N` to standard error.
#include <fl/Headers.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream in(line);
    std::string cell;
    while (std::getline(in, cell, ',')) cells.push_back(cell);
    return cells;
}

int main(int argc, char** argv) {
    if (argc < 3 || argc > 5) {
        std::fprintf(stderr, "usage: peer FILE.fll INPUTS.csv [MACHEPS [TIMED]]\n");
        return 64;
    }
    if (argc >= 4) fl::fuzzylite::setMachEps(std::atof(argv[3]));
    const long timed = argc == 5 ? std::atol(argv[4]) : 0;
    std::ifstream fll(argv[1]);
    std::stringstream text;
    text << fll.rdbuf();
    fl::Engine* engine = nullptr;
    try {
        engine = fl::FllImporter().fromString(text.str());
    } catch (std::exception& e) {
        std::fprintf(stderr, "fuzzylite cannot import %s: %s\n", argv[1], e.what());
        return 2;
    }
    std::ifstream csv(argv[2]);
    std::string line;
    std::getline(csv, line);
    const std::vector<std::string> names = split(line);
    std::vector<fl::InputVariable*> inputs;
    for (std::size_t i = 0; i < names.size(); ++i) {
        // A column named as our reader renamed the variable (`input_`) is the one in its place.
        if (engine->hasInputVariable(names[i])) {
            inputs.push_back(engine->getInputVariable(names[i]));
        } else if (i < engine->numberOfInputVariables()) {
            inputs.push_back(engine->getInputVariable(i));
        } else {
            std::fprintf(stderr, "no input variable `%s`\n", names[i].c_str());
            return 2;
        }
    }
    const std::vector<fl::OutputVariable*>& outputs = engine->outputVariables();
    for (std::size_t i = 0; i < outputs.size(); ++i)
        std::printf("%s%s", i ? "," : "", outputs[i]->getName().c_str());
    std::printf("\n");
    std::vector<std::vector<double>> rows;
    while (std::getline(csv, line)) {
        if (line.empty()) continue;
        const std::vector<std::string> cells = split(line);
        std::vector<double> row;
        for (std::size_t i = 0; i < inputs.size(); ++i) row.push_back(std::strtod(cells.at(i).c_str(), nullptr));
        rows.push_back(row);
    }
    for (const std::vector<double>& row : rows) {
        for (std::size_t i = 0; i < inputs.size(); ++i) inputs[i]->setValue(row[i]);
        try {
            engine->process();
        } catch (std::exception& e) {
            std::fprintf(stderr, "fuzzylite failed to process: %s\n", e.what());
            return 2;
        }
        for (std::size_t i = 0; i < outputs.size(); ++i)
            std::printf("%s%.17g", i ? "," : "", outputs[i]->getValue());
        std::printf("\n");
    }
    if (timed > 0 && !rows.empty()) {
        const long passes = std::max(1L, timed / static_cast<long>(rows.size()));
        std::vector<double> runs;
        double sink = 0;
        for (int run = 0; run < 15; ++run) {
            const auto start = std::chrono::steady_clock::now();
            for (long pass = 0; pass < passes; ++pass) {
                for (const std::vector<double>& row : rows) {
                    for (std::size_t i = 0; i < inputs.size(); ++i) inputs[i]->setValue(row[i]);
                    engine->process();
                    sink += outputs[0]->getValue();
                }
            }
            const std::chrono::duration<double, std::nano> took = std::chrono::steady_clock::now() - start;
            runs.push_back(took.count() / static_cast<double>(passes * rows.size()));
        }
        std::sort(runs.begin(), runs.end());
        std::fprintf(stderr, "median_ns_per_eval %.1f%s\n", runs[runs.size() / 2], sink == 1.5e300 ? " " : "");
    }
    delete engine;
    return 0;
}
