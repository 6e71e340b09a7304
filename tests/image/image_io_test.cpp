#include "io/image_io.h"

#include "core/error.h"
#include "io/file_write.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <stdlib.h>
#include <string>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace illum::io {
namespace {

namespace fs = std::filesystem;
using image::Image;

// A fresh, empty folder per test, removed afterwards.
class ImageIo : public ::testing::Test {
protected:
    void SetUp() override {
        std::string tmpl = (fs::temp_directory_path() / "illum-image-io-XXXXXX").string();
        ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
        m_dir = tmpl;
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(m_dir, ec);
    }

    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(m_dir)) names.push_back(e.path().filename());
        return names;
    }

    fs::path m_dir;
};

std::string read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary);
    out << bytes;
}

Image random_image(int w, int h, float lo, float hi) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<float> dist(lo, hi);
    Image img(w, h);
    for (Color& c : img.pixels) c = Color(dist(rng), dist(rng), dist(rng));
    return img;
}

TEST_F(ImageIo, PfmRoundTripIsExact) {
    Image img = random_image(5, 3, -2.0f, 10.0f);
    fs::path p = m_dir / "a.pfm";
    write_image(img, p, Encoding::Srgb);  // encoding is ignored for PFM
    Image back = read_image(p);
    ASSERT_EQ(back.width, 5);
    ASSERT_EQ(back.height, 3);
    EXPECT_EQ(back.pixels, img.pixels);
}

TEST_F(ImageIo, PfmLayoutIsLittleEndianBottomRowFirst) {
    Image img(2, 2, Color(0.0f));
    img.at(0, 1) = Color(1.0f, 2.0f, 3.0f);  // bottom left: stored first
    fs::path p = m_dir / "b.pfm";
    write_image(img, p, Encoding::Raw);
    std::string bytes = read_bytes(p);
    const std::string header = "PF\n2 2\n-1.0\n";
    ASSERT_EQ(bytes.size(), header.size() + 2 * 2 * 3 * 4);
    EXPECT_EQ(bytes.substr(0, header.size()), header);
    uint32_t first = 0;
    for (int i = 0; i < 4; ++i) {
        first |= static_cast<uint32_t>(static_cast<unsigned char>(bytes[header.size() + i]))
                 << (8 * i);
    }
    EXPECT_EQ(std::bit_cast<float>(first), 1.0f);
}

TEST_F(ImageIo, ReadsBigEndianAndGreyPfm) {
    std::string be = "PF\n1 1\n1.0\n";
    for (float f : {0.25f, 0.5f, 4.0f}) {
        auto bits = std::bit_cast<uint32_t>(f);
        for (int i = 3; i >= 0; --i) be.push_back(static_cast<char>(bits >> (8 * i)));
    }
    write_bytes(m_dir / "be.pfm", be);
    EXPECT_EQ(read_image(m_dir / "be.pfm").pixels[0], Color(0.25f, 0.5f, 4.0f));

    std::string grey = "Pf 1 2 -1\n";
    for (float f : {0.125f, 0.75f}) {  // bottom row first
        auto bits = std::bit_cast<uint32_t>(f);
        for (int i = 0; i < 4; ++i) grey.push_back(static_cast<char>(bits >> (8 * i)));
    }
    write_bytes(m_dir / "grey.pfm", grey);
    Image g = read_image(m_dir / "grey.pfm");
    EXPECT_EQ(g.at(0, 0), Color(0.75f));
    EXPECT_EQ(g.at(0, 1), Color(0.125f));
}

TEST_F(ImageIo, PngRawRoundTripIsExact) {
    Image img(7, 4);
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        auto k = static_cast<float>((i * 37) % 256);
        img.pixels[i] = Color(k, 255.0f - k, static_cast<float>(i % 256)) / 255.0f;
    }
    fs::path p = m_dir / "a.png";
    write_image(img, p, Encoding::Raw);
    Image back = read_image(p);
    ASSERT_EQ(back.width, 7);
    ASSERT_EQ(back.height, 4);
    EXPECT_EQ(back.pixels, img.pixels);
}

TEST_F(ImageIo, PngRawRoundsAndClamps) {
    Image img(4, 1);
    img.at(0, 0) = Color(0.51f / 255.0f, 0.49f / 255.0f, 0.2f);  // -> 1, 0, 51
    img.at(1, 0) = Color(-1.0f, 2.0f, 1.0f);                     // -> 0, 255, 255
    img.at(2, 0) = Color(0.5f);                                  // 127.5 -> 128
    fs::path p = m_dir / "r.png";
    write_image(img, p, Encoding::Raw);
    Image back = read_image(p);
    EXPECT_EQ(back.at(0, 0) * 255.0f, Color(1.0f, 0.0f, 51.0f));
    EXPECT_EQ(back.at(1, 0) * 255.0f, Color(0.0f, 255.0f, 255.0f));
    EXPECT_EQ(back.at(2, 0) * 255.0f, Color(128.0f));
}

TEST_F(ImageIo, PngSrgbEncodes) {
    Image img(1, 1, Color(0.5f, 0.0f, 1.0f));
    fs::path p = m_dir / "s.PNG";  // the extension is matched without regard to case
    write_image(img, p, Encoding::Srgb);
    EXPECT_EQ(read_image(p).pixels[0] * 255.0f, Color(188.0f, 0.0f, 255.0f));
}

TEST_F(ImageIo, PngRowZeroIsTop) {
    Image img(1, 2, Color(0.0f));
    img.at(0, 0) = Color(1.0f);
    fs::path p = m_dir / "top.png";
    write_image(img, p, Encoding::Raw);
    Image back = read_image(p);
    EXPECT_EQ(back.at(0, 0), Color(1.0f));
    EXPECT_EQ(back.at(0, 1), Color(0.0f));
}

TEST_F(ImageIo, OverwritesAndLeavesNoTemporary) {
    fs::path p = m_dir / "o.png";
    write_bytes(p, "old contents");
    write_image(Image(3, 3, Color(1.0f)), p, Encoding::Raw);
    EXPECT_EQ(read_image(p).pixels[0], Color(1.0f));
    EXPECT_EQ(entries(), std::vector<std::string>{"o.png"});
    EXPECT_EQ(fs::status(p).permissions() & fs::perms::others_read, fs::perms::others_read);
}

TEST_F(ImageIo, UnknownExtensionListsSupportedAndTouchesNothing) {
    fs::path p = m_dir / "x.bmp";
    write_bytes(p, "old contents");
    try {
        write_image(Image(2, 2), p, Encoding::Raw);
        FAIL() << "no IoError";
    } catch (const IoError& e) {
        std::string msg = e.what();
        EXPECT_NE(msg.find("cannot write '" + p.string() + "'"), std::string::npos) << msg;
        EXPECT_NE(msg.find(".png, .pfm"), std::string::npos) << msg;
    }
    EXPECT_EQ(read_bytes(p), "old contents");
    EXPECT_EQ(entries(), std::vector<std::string>{"x.bmp"});
    EXPECT_THROW(write_image(Image(2, 2), m_dir / "noext", Encoding::Raw), IoError);
    EXPECT_EQ(entries(), std::vector<std::string>{"x.bmp"});
}

TEST_F(ImageIo, MissingFolderThrowsNamingPathAndReason) {
    fs::path p = m_dir / "no" / "such" / "dir" / "a.png";
    try {
        write_image(Image(2, 2), p, Encoding::Raw);
        FAIL() << "no IoError";
    } catch (const IoError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "cannot write '" + p.string() + "': " + std::strerror(ENOENT));
    }
    EXPECT_TRUE(entries().empty());
}

// The rename fails (the target is a folder): the target is untouched and the temporary gone.
TEST_F(ImageIo, FailedRenameRemovesTemporary) {
    fs::path p = m_dir / "d.png";
    fs::create_directory(p);
    write_bytes(p / "inside", "x");
    EXPECT_THROW(write_image(Image(2, 2), p, Encoding::Raw), IoError);
    EXPECT_TRUE(fs::is_directory(p));
    EXPECT_EQ(read_bytes(p / "inside"), "x");
    EXPECT_EQ(entries(), std::vector<std::string>{"d.png"});
}

TEST_F(ImageIo, UnwritableFolderThrows) {
    if (::geteuid() == 0) GTEST_SKIP() << "root ignores folder permissions";
    fs::path sub = m_dir / "ro";
    fs::create_directory(sub);
    fs::permissions(sub, fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_THROW(write_image(Image(2, 2), sub / "a.png", Encoding::Raw), IoError);
    fs::permissions(sub, fs::perms::owner_all);
    EXPECT_TRUE(fs::is_empty(sub));
}

// -o onto a symbolic link writes the file it leads to (through a chain, relative targets
// taken from each link's folder) and keeps the links.
TEST_F(ImageIo, WritesThroughSymbolicLinks) {
    fs::create_directory(m_dir / "real");
    write_bytes(m_dir / "real" / "target.png", "old contents");
    fs::create_symlink("real/target.png", m_dir / "hop.png");
    fs::create_symlink(m_dir / "hop.png", m_dir / "link.png");
    write_image(Image(3, 2, Color(1.0f)), m_dir / "link.png", Encoding::Raw);
    EXPECT_TRUE(fs::is_symlink(m_dir / "link.png"));
    EXPECT_TRUE(fs::is_symlink(m_dir / "hop.png"));
    EXPECT_EQ(read_image(m_dir / "real" / "target.png").width, 3);
    EXPECT_EQ((std::vector<std::string>{"target.png"}), [&] {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(m_dir / "real"))
            names.push_back(e.path().filename());
        return names;
    }());
    // A dangling link: its target is created, as a shell redirection does.
    fs::create_symlink("new.pfm", m_dir / "dangling.pfm");
    write_image(Image(2, 2), m_dir / "dangling.pfm", Encoding::Raw);
    EXPECT_TRUE(fs::is_symlink(m_dir / "dangling.pfm"));
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(m_dir / "new.pfm")));
    // A loop of links is an error, not a hang.
    fs::create_symlink("loop2.png", m_dir / "loop1.png");
    fs::create_symlink("loop1.png", m_dir / "loop2.png");
    EXPECT_THROW(write_image(Image(2, 2), m_dir / "loop1.png", Encoding::Raw), IoError);
}

TEST_F(ImageIo, ReplacedFileKeepsItsPermissions) {
    fs::path p = m_dir / "private.pfm";
    write_bytes(p, "old");
    ::chmod(p.c_str(), 0600);
    write_image(Image(2, 2), p, Encoding::Raw);
    struct stat st {};
    ASSERT_EQ(::stat(p.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600u);
    EXPECT_EQ(read_image(p).width, 2);
}

// A FIFO is written into (a reader gets the bytes), not replaced by a regular file.
TEST_F(ImageIo, WritesStraightIntoAFifo) {
    fs::path fifo = m_dir / "pipe.pfm";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    std::string received;
    std::thread reader([&] { received = read_bytes(fifo); });
    Image img = random_image(5, 4, -1.0f, 2.0f);
    write_image(img, fifo, Encoding::Raw);
    reader.join();
    struct stat st {};
    ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode));
    write_bytes(m_dir / "copy.pfm", received);
    EXPECT_EQ(read_image(m_dir / "copy.pfm").pixels, img.pixels);
    // A FIFO without an extension gets a PNG.
    ASSERT_EQ(::mkfifo((m_dir / "pipe").c_str(), 0644), 0);
    std::thread png_reader([&] { received = read_bytes(m_dir / "pipe"); });
    write_image(Image(2, 2), m_dir / "pipe", Encoding::Raw);
    png_reader.join();
    EXPECT_EQ(received.substr(1, 3), "PNG");
}

TEST_F(ImageIo, WritesToDevNullWithoutReplacingIt) {
    write_image(Image(4, 4), "/dev/null", Encoding::Raw);
    struct stat st {};
    ASSERT_EQ(::lstat("/dev/null", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
    EXPECT_TRUE(entries().empty());
}

// /proc/self/fd/N (where /dev/stdout leads) is written through the open file, appending, as
// a shell's >> would; without an extension the image is a PNG.
TEST_F(ImageIo, WritesThroughProcFdLinks) {
    fs::path p = m_dir / "stdout.txt";
    int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_GE(fd, 0);
    std::string self = "/proc/self/fd/" + std::to_string(fd);
    EXPECT_TRUE(writes_straight(self));
    write_file_atomically(self, std::vector<unsigned char>{'a', 'b'});
    write_file_atomically(self, std::vector<unsigned char>{'c'});
    EXPECT_EQ(read_bytes(p), "abc");
    ASSERT_EQ(::ftruncate(fd, 0), 0);
    write_image(Image(2, 2), self, Encoding::Raw);
    ::close(fd);
    EXPECT_EQ(read_bytes(p).substr(1, 3), "PNG");
    EXPECT_EQ(entries(), std::vector<std::string>{"stdout.txt"});
    EXPECT_FALSE(writes_straight(p));
}

TEST_F(ImageIo, LongFileNamesWork) {
    std::string name(246, 'n');
    name += ".pfm";  // 250 characters: the temporary's name must not exceed NAME_MAX (255)
    write_image(Image(2, 2, Color(0.5f)), m_dir / name, Encoding::Raw);
    EXPECT_EQ(read_image(m_dir / name).pixels[0], Color(0.5f));
    EXPECT_EQ(entries(), std::vector<std::string>{name});
}

TEST_F(ImageIo, WritesInParts) {
    std::vector<unsigned char> a = {'a', 'b'}, b, c = {'c'};
    std::span<const unsigned char> parts[] = {a, b, c};
    write_file_atomically(m_dir / "parts.txt", parts);
    EXPECT_EQ(read_bytes(m_dir / "parts.txt"), "abc");
    EXPECT_EQ(entries(), std::vector<std::string>{"parts.txt"});
}

TEST_F(ImageIo, EmptyImageThrows) {
    EXPECT_THROW(write_image(Image(), m_dir / "e.png", Encoding::Raw), IoError);
    EXPECT_TRUE(entries().empty());
}

TEST_F(ImageIo, ReadErrors) {
    EXPECT_THROW(read_image(m_dir / "missing.png"), IoError);
    write_bytes(m_dir / "junk.png", "this is not an image");
    EXPECT_THROW(read_image(m_dir / "junk.png"), IoError);
    write_bytes(m_dir / "short.pfm", "PF\n4 4\n-1.0\n0123");
    EXPECT_THROW(read_image(m_dir / "short.pfm"), IoError);
    write_bytes(m_dir / "bad.pfm", "PF\nfour 4\n-1.0\n");
    EXPECT_THROW(read_image(m_dir / "bad.pfm"), IoError);
    std::string png = read_bytes(m_dir / "junk.png");
    write_bytes(m_dir / "trunc.png", std::string("\x89PNG\r\n\x1a\n", 8) + "garbage");
    EXPECT_THROW(read_image(m_dir / "trunc.png"), IoError);
}

}  // namespace
}  // namespace illum::io
