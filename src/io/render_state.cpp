#include "io/render_state.h"

#include "core/error.h"
#include "io/file_write.h"
#include "io/image_io.h"
#include "io/scene_write.h"

#include <bit>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fcntl.h>
#include <map>
#include <sys/stat.h>
#include <type_traits>
#include <unistd.h>
#include <zlib.h>

namespace illum::io {

namespace fs = std::filesystem;

// The sums are written and read as they lie in memory.
static_assert(std::endian::native == std::endian::little, "the state format is little-endian");
static_assert(sizeof(DVec3) == 3 * sizeof(double));

namespace {

constexpr unsigned char magic[8] = {0x89, 'I', 'L', 'S', 'T', 'A', 'T', 'E'};
constexpr uint32_t format_version = 1;
constexpr uint32_t max_header = 64 * 1024;
constexpr size_t prefix_size = 16;  // magic, version, header length

/// A 64-bit hash of a sequence of values, word by word (not cryptographic: it tells an
/// accidental change, not a forged one).
class Hasher {
public:
    void bytes(const void* data, size_t size) {
        const auto* p = static_cast<const unsigned char*>(data);
        word(size);
        for (; size >= 8; p += 8, size -= 8) {  // size >= 8: p is not null
            uint64_t w;
            std::memcpy(&w, p, 8);
            word(w);
        }
        uint64_t tail = 0;
        if (size > 0) std::memcpy(&tail, p, size);  // p may be null for an empty array
        word(tail);
    }
    template <class T>
    void value(const T& v) {
        static_assert(std::is_trivially_copyable_v<T> &&
                      std::has_unique_object_representations_v<T>);
        bytes(&v, sizeof v);
    }
    void value(float f) { value(std::bit_cast<uint32_t>(f)); }
    void value(bool b) { value(static_cast<uint32_t>(b)); }
    void text(const std::string& s) { bytes(s.data(), s.size()); }
    template <class V>
    void vec(const V& v) {
        for (int i = 0; i < V::length(); ++i) value(v[i]);
    }
    template <class T>
    void array(const std::vector<T>& v) {
        static_assert(sizeof(T) % sizeof(float) == 0 && std::is_trivially_copyable_v<T>);
        bytes(v.data(), v.size() * sizeof(T));  // float vectors: their bits
    }
    uint64_t get() const { return m_h; }

private:
    void word(uint64_t w) {
        m_h ^= w * 0x9E3779B97F4A7C15ull;
        m_h = ((m_h << 29) | (m_h >> 35)) * 0xBF58476D1CE4E5B9ull;
    }
    uint64_t m_h = 0x243F6A8885A308D3ull;
};

template <class E>
uint32_t code(E e) {
    return static_cast<uint32_t>(e);
}

[[noreturn]] void fail_read(const fs::path& path, const std::string& reason) {
    throw IoError("cannot read the render state '" + path.string() + "': " + reason);
}

std::string hex(uint64_t v) {
    char buf[17];
    for (int i = 15; i >= 0; --i, v >>= 4) buf[i] = "0123456789abcdef"[v & 15];
    buf[16] = 0;
    return buf;
}

struct DigestPart {
    const char* key;    ///< in the header: scene.<key>
    const char* label;  ///< in messages: "the scene's <label> changed"
    uint64_t SceneDigest::*member;
};
const DigestPart digest_parts[] = {
    {"camera", "camera", &SceneDigest::camera},
    {"background", "background", &SceneDigest::background},
    {"render", "[render] settings", &SceneDigest::render},
    {"lights", "lights", &SceneDigest::lights},
    {"materials", "materials", &SceneDigest::materials},
    {"objects", "objects", &SceneDigest::objects},
    {"textures", "textures", &SceneDigest::textures},
};

std::string header_text(const RenderStateInfo& info) {
    std::string h;
    auto line = [&](const std::string& key, const std::string& value) {
        h += key + " " + value + "\n";
    };
    line("version", info.version);
    line("width", std::to_string(info.width));
    line("height", std::to_string(info.height));
    line("spp", std::to_string(info.spp));
    line("seed", std::to_string(info.seed));
    line("max_depth", std::to_string(info.max_depth));
    line("filter", info.filter);
    line("sampler", info.sampler);
    line("nonfinite", std::to_string(info.nonfinite_samples));
    for (const DigestPart& d : digest_parts)
        line(std::string("scene.") + d.key, hex(info.scene.*d.member));
    return h;
}

void put_u32(unsigned char* p, uint32_t v) {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}

uint32_t get_u32(const unsigned char* p) {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(p[i]) << (8 * i);
    return v;
}

template <class T>
bool parse_number(const std::string& s, T& out, int base = 10) {
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out, base);
    return ec == std::errc() && end == s.data() + s.size();
}

uLong crc_of(uLong crc, const void* data, size_t size) {
    return crc32_z(crc, static_cast<const Bytef*>(data), size);
}

}  // namespace

SceneDigest scene_digest(const scene::Scene& s) {
    SceneDigest d;
    {
        Hasher h;
        const scene::Camera& c = s.camera;
        h.vec(c.eye);
        h.vec(c.target);
        h.vec(c.up);
        h.value(c.fov);
        h.value(c.near);
        h.value(c.far);
        h.value(code(c.projection));
        h.value(c.ortho_height);
        d.camera = h.get();
    }
    {
        Hasher h;
        h.vec(s.image.background);
        d.background = h.get();
    }
    {
        Hasher h;
        const scene::RenderSettings& r = s.render;
        h.value(code(r.shading));
        h.value(code(r.model));
        h.vec(r.global_ambient);
        h.value(r.local_viewer);
        h.value(r.two_sided);
        h.value(code(r.flat_rule));  // max_depth: compared by name
        d.render = h.get();
    }
    {
        Hasher h;
        h.value(s.lights.size());
        for (scene::Light l : s.lights) {
            // As the scene writer writes it: every key a light has, so that a new one counts
            // without a line here; the values it leaves out are those that change nothing.
            l.name.clear();
            h.text(to_toml(l));
        }
        d.lights = h.get();
    }
    {
        Hasher h;
        h.value(s.materials.size());
        for (const scene::Material& m : s.materials) {
            h.vec(m.ambient);
            h.vec(m.diffuse);
            h.vec(m.specular);
            h.vec(m.emission);
            h.value(m.shininess);
            h.vec(m.reflectivity);
            h.vec(m.transmission);
            h.value(m.ior);
            h.value(m.opacity);
            const scene::TextureMap& t = m.texture;
            h.value(code(t.sampler.wrap_s));
            h.value(code(t.sampler.wrap_t));
            h.value(code(t.sampler.min_filter));
            h.value(code(t.sampler.mag_filter));
            h.value(code(t.color_space));
            h.vec(t.scale);
            h.vec(t.offset);
            h.value(t.rotation);
            h.value(t.index);
            h.value(m.illum_model);
            h.value(m.pbr.has_value());
            if (m.pbr) {
                h.vec(m.pbr->base_color);
                h.value(m.pbr->metallic);
                h.value(m.pbr->roughness);
            }
            h.value(m.back.has_value());
            if (m.back) {
                h.vec(m.back->ambient);
                h.vec(m.back->diffuse);
                h.vec(m.back->specular);
                h.vec(m.back->emission);
                h.value(m.back->shininess);
            }
        }
        d.materials = h.get();
    }
    {
        Hasher h;
        h.value(s.objects.size());
        for (const scene::Object& o : s.objects) {
            h.value(code(o.shape));
            h.value(o.radius);
            h.value(o.stacks);
            h.value(o.slices);
            h.value(o.part);
            h.value(o.normals ? code(*o.normals) + 1 : 0u);
            h.value(o.crease_angle);
            h.value(o.infinite);
            h.value(o.subdivide);
            h.value(code(o.scheme));
            h.array(o.mesh.positions);
            h.array(o.mesh.normals);
            h.array(o.mesh.uvs);
            h.array(o.mesh.indices);
            h.vec(o.translate);
            h.vec(o.rotate);
            h.vec(o.scale);
            h.value(o.material);
        }
        d.objects = h.get();
    }
    {
        Hasher h;
        h.value(s.textures.size());
        for (const scene::Texture& t : s.textures) {
            h.value(t.levels.size());
            for (const scene::TextureLevel& l : t.levels) {
                h.value(l.width);
                h.value(l.height);
                h.array(l.texels);
            }
        }
        d.textures = h.get();
    }
    return d;
}

fs::path render_state_path(const fs::path& image) {
    fs::path p = image;
    p += ".illum-state";
    return p;
}

void write_render_state(const fs::path& path, const RenderStateInfo& info,
                        std::span<const DVec3> sum, std::span<const DVec3> sum_sq) {
    const size_t pixels = static_cast<size_t>(info.width) * static_cast<size_t>(info.height);
    if (sum.size() != pixels || sum_sq.size() != pixels)
        throw IoError("cannot write '" + path.string() + "': the film is not the image's size");
    std::string header = header_text(info);
    std::vector<unsigned char> prefix(prefix_size);
    std::memcpy(prefix.data(), magic, 8);
    put_u32(prefix.data() + 8, format_version);
    put_u32(prefix.data() + 12, static_cast<uint32_t>(header.size()));
    auto as_bytes = [](const void* p, size_t n) {
        return std::span<const unsigned char>(static_cast<const unsigned char*>(p), n);
    };
    std::span<const unsigned char> parts[5] = {prefix,
                                               as_bytes(header.data(), header.size()),
                                               as_bytes(sum.data(), sum.size_bytes()),
                                               as_bytes(sum_sq.data(), sum_sq.size_bytes()),
                                               {}};
    uLong crc = crc32_z(0L, Z_NULL, 0);
    for (int i = 0; i < 4; ++i) crc = crc_of(crc, parts[i].data(), parts[i].size());
    unsigned char trailer[4];
    put_u32(trailer, static_cast<uint32_t>(crc));
    parts[4] = as_bytes(trailer, 4);
    write_file_atomically(path, std::span<const std::span<const unsigned char>>(parts));
}

RenderState read_render_state(const fs::path& path) {
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail_read(path, std::strerror(errno));
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0) fail_read(path, std::strerror(errno));
    if (!S_ISREG(st.st_mode)) fail_read(path, "not a regular file");
    const uint64_t file_size = static_cast<uint64_t>(st.st_size);
    uLong crc = crc32_z(0L, Z_NULL, 0);
    uint64_t offset = 0;
    auto read_exact = [&](void* dst, size_t n, const char* what) {
        auto* p = static_cast<unsigned char*>(dst);
        size_t done = 0;
        while (done < n) {
            ssize_t r = ::read(fd, p + done, n - done);
            if (r < 0 && errno == EINTR) continue;
            if (r < 0) fail_read(path, std::strerror(errno));
            if (r == 0)
                fail_read(path, "truncated in the " + std::string(what) + " (" +
                                    std::to_string(file_size) + " bytes)");
            done += static_cast<size_t>(r);
        }
        offset += n;
    };

    unsigned char prefix[prefix_size];
    read_exact(prefix, prefix_size, "file header");
    if (std::memcmp(prefix, magic, 8) != 0) fail_read(path, "not an illum render state");
    uint32_t version = get_u32(prefix + 8);
    if (version != format_version)
        fail_read(path, "format version " + std::to_string(version) +
                            "; this illum reads version " + std::to_string(format_version));
    uint32_t header_size = get_u32(prefix + 12);
    if (header_size > max_header)
        fail_read(path, "corrupt (header length " + std::to_string(header_size) + ")");
    std::string header(header_size, '\0');
    read_exact(header.data(), header_size, "header");
    crc = crc_of(crc, prefix, prefix_size);
    crc = crc_of(crc, header.data(), header.size());

    std::map<std::string, std::string> values;
    for (size_t pos = 0; pos < header.size();) {
        size_t end = header.find('\n', pos);
        if (end == std::string::npos) fail_read(path, "corrupt header");
        std::string line = header.substr(pos, end - pos);
        size_t space = line.find(' ');
        if (space == std::string::npos) fail_read(path, "corrupt header");
        values[line.substr(0, space)] = line.substr(space + 1);
        pos = end + 1;
    }
    auto get = [&](const std::string& key) -> const std::string& {
        auto it = values.find(key);
        if (it == values.end()) fail_read(path, "corrupt header (no " + key + ")");
        return it->second;
    };
    RenderState state;
    RenderStateInfo& info = state.info;
    info.version = get("version");
    info.filter = get("filter");
    info.sampler = get("sampler");
    bool ok = parse_number(get("width"), info.width) && parse_number(get("height"), info.height) &&
              parse_number(get("spp"), info.spp) && parse_number(get("seed"), info.seed) &&
              parse_number(get("max_depth"), info.max_depth) &&
              parse_number(get("nonfinite"), info.nonfinite_samples);
    for (const DigestPart& d : digest_parts)
        ok = ok && parse_number(get(std::string("scene.") + d.key), info.scene.*d.member, 16);
    if (!ok || info.width < 1 || info.height < 1 || info.width > 32768 || info.height > 32768)
        fail_read(path, "corrupt header");

    // The size must match before anything is allocated for the sums.
    const size_t pixels = static_cast<size_t>(info.width) * static_cast<size_t>(info.height);
    const uint64_t expected = prefix_size + header_size + 2 * pixels * sizeof(DVec3) + 4;
    if (file_size != expected) {
        fail_read(path, (file_size < expected ? "truncated: " : "corrupt: ") +
                            std::to_string(file_size) + " bytes, " + std::to_string(expected) +
                            " expected for " + std::to_string(info.width) + "x" +
                            std::to_string(info.height) + " pixels");
    }
    state.sum.resize(pixels);
    state.sum_sq.resize(pixels);
    read_exact(state.sum.data(), pixels * sizeof(DVec3), "sums");
    read_exact(state.sum_sq.data(), pixels * sizeof(DVec3), "sums");
    crc = crc_of(crc, state.sum.data(), pixels * sizeof(DVec3));
    crc = crc_of(crc, state.sum_sq.data(), pixels * sizeof(DVec3));
    unsigned char trailer[4];
    read_exact(trailer, 4, "checksum");
    if (get_u32(trailer) != static_cast<uint32_t>(crc))
        fail_read(path, "corrupt (checksum mismatch)");
    return state;
}

std::vector<std::string> render_state_differences(const RenderStateInfo& state,
                                                  const RenderStateInfo& now) {
    std::vector<std::string> out;
    auto compare = [&](const char* what, const std::string& a, const std::string& b) {
        if (a != b) out.push_back(std::string(what) + ": " + a + " in the state, " + b + " now");
    };
    compare("illum version", state.version, now.version);
    compare("image size", std::to_string(state.width) + "x" + std::to_string(state.height),
            std::to_string(now.width) + "x" + std::to_string(now.height));
    compare("seed", std::to_string(state.seed), std::to_string(now.seed));
    compare("filter", state.filter, now.filter);
    compare("sampler", state.sampler, now.sampler);
    compare("max_depth", std::to_string(state.max_depth), std::to_string(now.max_depth));
    for (const DigestPart& d : digest_parts) {
        if (state.scene.*d.member != now.scene.*d.member)
            out.push_back(std::string("the scene's ") + d.label + " changed");
    }
    return out;
}

}  // namespace illum::io
