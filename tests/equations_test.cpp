// Every equation of the lecture (Eqs 14-37 .. 14-48) is tagged "[Eq 14-NN]" at the line of lib/
// that implements it, and named in at least one test (docs/equations.md maps them).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string ReadTree(const fs::path& root, const std::string& skip_file = "") {
    std::string all;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
        if (!entry.is_regular_file()) continue;
        std::string ext = entry.path().extension().string();
        if (ext != ".cpp" && ext != ".h") continue;
        if (!skip_file.empty() && entry.path().filename() == skip_file) continue;
        std::ifstream in(entry.path());
        std::stringstream ss;
        ss << in.rdbuf();
        all += ss.str();
    }
    return all;
}

TEST(Equations, EveryEquationIsTaggedInLibAndNamedInATest) {
    const fs::path src(SHADELAB_SOURCE_DIR);
    const std::string lib = ReadTree(src / "lib");
    const std::string tests = ReadTree(src / "tests", "equations_test.cpp");
    for (int n = 37; n <= 48; ++n) {
        std::string tag = "[Eq 14-" + std::to_string(n) + "]";
        std::string name = "14-" + std::to_string(n);
        EXPECT_NE(lib.find(tag), std::string::npos) << tag << " is not tagged anywhere in lib/";
        EXPECT_NE(tests.find(name), std::string::npos) << "Eq " << name << " is not named in any test";
    }
}

}  // namespace
