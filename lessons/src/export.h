// `shadelab export`: every figure of each lesson as PNG and SVG, plus index.md and index.json.
// Everything is built in memory first; files are written only when every figure of every
// lesson succeeded, each one atomically, so a bad lesson leaves no partial output.
#pragma once

#include <string>
#include <vector>

#include "figures.h"
#include "lesson.h"

namespace shadelab::lessons {

struct ExportOptions {
    std::string out_dir = "figures";
    bool quick = false;
    int png_scale = 1;  // PNGs at this many times the figure's size (1 to kMaxPngScale; SVGs are vectors)
};

struct ExportedFigure {
    std::string lesson, name, kind, title, caption;
    int width = 0, height = 0;
    std::vector<std::string> files;  // relative to out_dir: "03-gouraud/triptych.png"
    std::vector<std::pair<std::string, double>> values;
    std::vector<std::string> notes;
};

struct ExportResult {
    std::vector<ExportedFigure> figures;
    std::vector<std::string> files;  // every file written, relative to out_dir, index files last
};

// Loads every lesson first (all errors before any output), then builds and writes.
ExportResult ExportLessons(const std::vector<std::string>& lessons, const ExportOptions& options);

// The figure files of one figure in memory: {relative path, bytes}; the PNG at `png_scale` times
// the figure's size.
std::vector<std::pair<std::string, std::string>> EncodeFigure(const Lesson& lesson, const FigureSpec& spec,
                                                             const FigureResult& result, int png_scale = 1);

}  // namespace shadelab::lessons
