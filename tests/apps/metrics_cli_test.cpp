// `illum metrics` end to end (the built binary, ILLUM_EXE): its numbers are the library's
// (image/metrics.h, tested against hand-computed values in tests/image), in text and JSON.
#include "image/metrics.h"
#include "io/image_io.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <sys/wait.h>

namespace illum {
namespace {

namespace fs = std::filesystem;

struct Outcome {
    int code = -1;
    std::string out, err;
};

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class MetricsCli : public ::testing::Test {
protected:
    void SetUp() override {
        m_dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "apps-metrics" /
                ::testing::UnitTest::GetInstance()->current_test_info()->name();
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }
    Outcome run(const std::string& args) const {
        std::string cmd = "cd '" + m_dir.string() + "' && '" + std::string(ILLUM_EXE) +
                          "' metrics " + args + " > out.txt 2> err.txt";
        int status = std::system(cmd.c_str());
        return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(m_dir / "out.txt"),
                slurp(m_dir / "err.txt")};
    }
    fs::path dir() const { return m_dir; }

private:
    fs::path m_dir;
};

/// A gradient and the same with a bright square: different, but alike.
std::pair<image::Image, image::Image> pair_of_images() {
    image::Image ref(32, 24), test(32, 24);
    for (int y = 0; y < 24; ++y) {
        for (int x = 0; x < 32; ++x) {
            Color c(static_cast<float>(x) / 31.0f, static_cast<float>(y) / 23.0f, 0.25f);
            ref.at(x, y) = c;
            test.at(x, y) = (x > 10 && x < 18 && y > 8 && y < 14) ? c + Color(0.3f) : c;
        }
    }
    return {test, ref};
}

double field(const std::string& json, const std::string& key) {
    std::smatch m;
    if (!std::regex_search(json, m, std::regex("\"" + key + "\": ([-0-9.e+]+)"))) return -1.0;
    return std::stod(m[1].str());
}

TEST_F(MetricsCli, PrintsTheLibrarysNumbers) {
    auto [test, ref] = pair_of_images();
    io::write_image(test, dir() / "test.pfm", Encoding::Raw);
    io::write_image(ref, dir() / "ref.pfm", Encoding::Raw);
    Outcome r = run("test.pfm ref.pfm --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NEAR(field(r.out, "rmse"), image::rmse(test, ref), 1e-12);
    EXPECT_NEAR(field(r.out, "relmse"), image::rel_mse(test, ref), 1e-12);
    EXPECT_NEAR(field(r.out, "ssim"), image::ssim(test, ref), 1e-12);
    EXPECT_NEAR(field(r.out, "relmse_epsilon"), 0.01, 0.0);
    EXPECT_EQ(field(r.out, "width"), 32.0);
    EXPECT_LT(field(r.out, "ssim"), 1.0);
    EXPECT_GT(field(r.out, "mean"), field(r.out, "reference_mean"));
    r = run("test.pfm ref.pfm --epsilon 0.5");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("relMSE"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("(ref^2 + 0.5)"), std::string::npos) << r.out;
    // An image against itself.
    r = run("ref.pfm ref.pfm --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(field(r.out, "rmse"), 0.0);
    EXPECT_EQ(field(r.out, "ssim"), 1.0);
}

TEST_F(MetricsCli, BadInputIsRefusedWithTheReason) {
    io::write_image(image::Image(8, 8, Color(0.5f)), dir() / "a.pfm", Encoding::Raw);
    io::write_image(image::Image(8, 4, Color(0.5f)), dir() / "b.pfm", Encoding::Raw);
    Outcome r = run("a.pfm b.pfm");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("a.pfm: error: 8x8, but the reference b.pfm is 8x4: the images must "
                         "be the same size"),
              std::string::npos)
        << r.err;
    r = run("a.pfm missing.pfm");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("missing.pfm"), std::string::npos) << r.err;
    r = run("a.pfm a.pfm --epsilon 0");
    EXPECT_EQ(r.code, 2) << r.err;
    r = run("a.pfm");
    EXPECT_EQ(r.code, 2) << r.err;
}

}  // namespace
}  // namespace illum
