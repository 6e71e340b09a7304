// The bad-input table (tests/bad_inputs/cases.toml) run against the built `illum` (ILLUM_EXE):
// each case in a fresh folder, with a time guard that turns a hang into a failure. Each must end
// by exit (never a signal) with its exit code and message, bounded output, and the folder as
// it was: an existing output untouched, no temporary or half-written file left.
// A second test keeps docs/reliability.md's table equal to the case file.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <signal.h>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace illum {
namespace {

namespace fs = std::filesystem;

const fs::path source_dir = ILLUM_SOURCE_DIR;
const fs::path cases_file = source_dir / "tests" / "bad_inputs" / "cases.toml";
const fs::path doc_file = source_dir / "docs" / "reliability.md";
constexpr int time_guard_seconds = 60;             // only to turn a hang into a failure
constexpr uintmax_t max_output_bytes = 64 * 1024;  // each of stdout and stderr
constexpr const char* precious = "an existing file that a failed command must not touch\n";
constexpr const char* table_begin = "<!-- bad-input-table:begin -->";
constexpr const char* table_end = "<!-- bad-input-table:end -->";

// ---- the case file -----------------------------------------------------------------------------

/// A file a case needs; generated (contents()) only when the case runs.
struct FileSpec {
    std::string name;
    bool dir = false;
    bool fifo = false;
    std::string symlink;                    // a symbolic link to this path
    std::string text;                       // text, or the bytes of hex
    std::string copy;                       // a file of the source tree
    std::string from;                       // a file that the case's `before` command wrote
    std::optional<size_t> bytes;            // copy, from: only the first bytes
    std::optional<size_t> flip;             // from: the offset of a byte whose bits are inverted
    std::string head, repeat, close, tail;  // head + count x repeat + count x close + tail
    size_t count = 0;                       // ("{i}" in repeat: the copy's number, from 1)

    std::string contents(const std::filesystem::path& dir) const;
};

struct Case {
    std::string id, group, what, args, message;
    std::string before;      // illum's arguments for a first run that must succeed
    bool on_stdout = false;  // the message is looked for on stdout (explain's tree)
    int exit = -1;
    std::vector<FileSpec> files;
    std::vector<std::string> creates;  // what a success may add besides its -o file
    std::vector<std::string> also;     // more excerpts stderr must contain (not in the doc)
    std::string ok_scene;
};

// gtest prints a failing case's parameter: its id, not its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.id; }

struct Group {
    std::string id, title;
};

struct CaseFile {
    std::string ok_scene;
    std::vector<Group> groups;
    std::vector<Case> cases;
};

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string hex_bytes(std::string hex) {
    std::erase_if(hex, [](char c) { return c == ' ' || c == '\n'; });
    if (hex.size() % 2 != 0) throw std::runtime_error("hex: odd number of digits");
    std::string out;
    for (size_t i = 0; i < hex.size(); i += 2) {
        out += static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16));
    }
    return out;
}

std::string FileSpec::contents(const fs::path& dir) const {
    if (!copy.empty() || !from.empty()) {
        std::string out = read_file(copy.empty() ? dir / from : source_dir / copy);
        if (bytes) out.resize(std::min(*bytes, out.size()));
        if (flip) {
            if (*flip >= out.size()) throw std::runtime_error(name + ": flip past the end");
            out[*flip] = static_cast<char>(~out[*flip]);
        }
        return out;
    }
    if (!repeat.empty()) {
        std::string out = head;
        out.reserve(head.size() + (repeat.size() + close.size()) * count + tail.size());
        for (size_t i = 0; i < count; ++i) {
            size_t from = 0;
            for (size_t at; (at = repeat.find("{i}", from)) != std::string::npos; from = at + 3) {
                out.append(repeat, from, at - from).append(std::to_string(i + 1));
            }
            out.append(repeat, from);
        }
        for (size_t i = 0; i < count; ++i) out += close;
        return out + tail;
    }
    return text;
}

FileSpec read_file_spec(const toml::table& t) {
    FileSpec f;
    f.name = t["name"].value_or(std::string());
    if (f.name.empty()) throw std::runtime_error("a [[case.file]] without a name");
    int kinds = 0;
    if (t["dir"].value_or(false)) {
        f.dir = true;
        ++kinds;
    }
    if (t["fifo"].value_or(false)) {
        f.fifo = true;
        ++kinds;
    }
    if (auto target = t["symlink"].value<std::string>()) {
        f.symlink = *target;
        ++kinds;
    }
    if (auto text = t["text"].value<std::string>()) {
        f.text = *text;
        ++kinds;
    }
    if (auto hex = t["hex"].value<std::string>()) {
        f.text = hex_bytes(*hex);
        ++kinds;
    }
    if (auto copy = t["copy"].value<std::string>()) {
        if (!fs::is_regular_file(source_dir / *copy)) throw std::runtime_error("no file " + *copy);
        f.copy = *copy;
        ++kinds;
    }
    if (auto from = t["from"].value<std::string>()) {
        f.from = *from;
        if (auto n = t["flip"].value<int64_t>()) f.flip = static_cast<size_t>(*n);
        ++kinds;
    }
    if (auto n = t["bytes"].value<int64_t>()) f.bytes = static_cast<size_t>(*n);
    if (auto repeat = t["repeat"].value<std::string>()) {
        f.repeat = *repeat;
        f.count = static_cast<size_t>(t["count"].value_or(int64_t{0}));
        f.head = t["head"].value_or(std::string());
        f.close = t["close"].value_or(std::string());
        f.tail = t["tail"].value_or(std::string());
        if (f.repeat.empty()) throw std::runtime_error(f.name + ": empty repeat");
        ++kinds;
    }
    if (kinds != 1) {
        throw std::runtime_error(f.name +
                                 ": give exactly one of text, hex, copy, from, repeat, "
                                 "dir, fifo, symlink");
    }
    return f;
}

/// Reads and checks the case file; throws std::runtime_error naming the problem.
CaseFile load_case_file() {
    toml::table root;
    try {
        root = toml::parse_file(cases_file.string());
    } catch (const toml::parse_error& e) {
        std::ostringstream s;
        s << e;
        throw std::runtime_error(s.str());
    }
    CaseFile file;
    file.ok_scene = root["common"]["ok_scene"].value_or(std::string());
    std::set<std::string> group_ids;
    if (const toml::array* groups = root["group"].as_array()) {
        for (const toml::node& g : *groups) {
            Group group{g.as_table()->at("id").value_or(std::string()),
                        g.as_table()->at("title").value_or(std::string())};
            if (!group_ids.insert(group.id).second) throw std::runtime_error("group " + group.id);
            file.groups.push_back(group);
        }
    }
    std::set<std::string> ids;
    const toml::array* cases = root["case"].as_array();
    if (!cases) throw std::runtime_error("no [[case]]");
    for (const toml::node& node : *cases) {
        const toml::table& t = *node.as_table();
        Case c;
        c.id = t["id"].value_or(std::string());
        c.group = t["group"].value_or(std::string());
        c.what = t["what"].value_or(std::string());
        c.args = t["args"].value_or(std::string("\x01"));
        c.exit = t["exit"].value_or(-1);
        c.message = t["message"].value_or(std::string());
        c.before = t["before"].value_or(std::string());
        const std::string stream = t["stream"].value_or(std::string("stderr"));
        c.on_stdout = stream == "stdout";
        auto fail = [&](const std::string& why) {
            throw std::runtime_error("case \"" + c.id + "\": " + why);
        };
        if (c.id.empty() ||
            c.id.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") != std::string::npos) {
            fail("id must be a-z, 0-9 and -");
        }
        if (!ids.insert(c.id).second) fail("a second case with this id");
        if (stream != "stderr" && stream != "stdout") fail("stream must be stderr or stdout");
        if (!group_ids.count(c.group)) fail("unknown group \"" + c.group + "\"");
        if (c.what.empty()) fail("no what");
        if (c.args == "\x01") fail("no args");
        if (c.exit < 0 || c.exit > 3) fail("exit must be 0, 1, 2 or 3");
        if (c.message.empty() || c.message.find('\n') != std::string::npos) {
            fail("message must be one non-empty line");
        }
        for (const std::string* s : {&c.what, &c.args, &c.message, &c.before}) {
            if (s->find('`') != std::string::npos) fail("no backticks, please (the doc's table)");
        }
        if (const toml::array* creates = t["creates"].as_array()) {
            for (const toml::node& n : *creates) c.creates.push_back(n.value_or(std::string()));
        }
        if (const toml::array* also = t["also"].as_array()) {
            for (const toml::node& n : *also) c.also.push_back(n.value_or(std::string()));
        }
        if (const toml::array* files = t["file"].as_array()) {
            for (const toml::node& f : *files) {
                try {
                    c.files.push_back(read_file_spec(*f.as_table()));
                } catch (const std::exception& e) {
                    fail(e.what());
                }
                if (!c.files.back().from.empty() && c.before.empty()) {
                    fail(c.files.back().name + ": from needs a before command");
                }
            }
        }
        c.ok_scene = file.ok_scene;
        file.cases.push_back(std::move(c));
    }
    return file;
}

/// The cases for the parameterised test; empty when the file is broken (CaseFile.IsValid says
/// why).
std::vector<Case> cases_or_none() {
    try {
        return load_case_file().cases;
    } catch (const std::exception&) {
        return {};
    }
}

// ---- the document's table ----------------------------------------------------------------------

std::string cell(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '|') out += '\\';
        out += c;
    }
    return out;
}

/// docs/reliability.md's table, as the case file says it must read.
std::string doc_table(const CaseFile& file) {
    std::ostringstream s;
    s << table_begin << "\n"
      << "<!-- Generated from tests/bad_inputs/cases.toml: edit that file, then run\n"
      << "     ILLUM_UPDATE_DOCS=1 build/tests/apps/bad_input_test --gtest_filter='CaseFile.*' "
         "-->\n\n"
      << "The tests try these " << file.cases.size() << " bad inputs.\n";
    for (const Group& g : file.groups) {
        s << "\n### " << g.title << "\n\n";
        std::vector<const Case*> rows;
        for (const Case& c : file.cases) {
            if (c.group == g.id) rows.push_back(&c);
        }
        if (rows.empty()) {
            s << "No rows yet.\n";
            continue;
        }
        s << "| id | input | command | exit | stderr contains |\n"
          << "|---|---|---|---|---|\n";
        for (const Case* c : rows) {
            s << "| `" << c->id << "` | " << cell(c->what) << " | ";
            if (!c->before.empty()) s << "`illum " << cell(c->before) << "`, then ";
            s << "`illum" << (c->args.empty() ? "" : " ") << cell(c->args) << "` | " << c->exit
              << " | " << (c->on_stdout ? "stdout: " : "") << "`" << cell(c->message) << "` |\n";
        }
    }
    s << table_end;
    return s.str();
}

TEST(CaseFile, IsValid) {
    try {
        CaseFile file = load_case_file();
        EXPECT_GE(file.cases.size(), 60u);
    } catch (const std::exception& e) {
        FAIL() << cases_file << ": " << e.what();
    }
}

TEST(CaseFile, DocumentListsExactlyTheCases) {
    CaseFile file;
    try {
        file = load_case_file();
    } catch (const std::exception& e) {
        FAIL() << e.what();
    }
    std::string doc = read_file(doc_file);
    size_t begin = doc.find(table_begin), end = doc.find(table_end);
    ASSERT_NE(begin, std::string::npos) << doc_file << " has no " << table_begin;
    ASSERT_NE(end, std::string::npos) << doc_file << " has no " << table_end;
    ASSERT_LT(begin, end);
    end += std::strlen(table_end);
    const std::string expected = doc_table(file);
    const std::string actual = doc.substr(begin, end - begin);
    if (actual != expected && std::getenv("ILLUM_UPDATE_DOCS")) {
        std::ofstream(doc_file, std::ios::binary)
            << doc.substr(0, begin) << expected << doc.substr(end);
        GTEST_SKIP() << "rewrote the table in " << doc_file;
    }
    EXPECT_EQ(actual, expected) << doc_file << "'s table differs from " << cases_file
                                << "; run with ILLUM_UPDATE_DOCS=1 to rewrite it";
}

// ---- running a case ----------------------------------------------------------------------------

/// Splits at spaces; '...' quotes a word that has spaces.
std::vector<std::string> split_args(const std::string& args) {
    std::vector<std::string> out;
    std::string word;
    bool in_word = false, quoted = false;
    for (char c : args) {
        if (c == '\'') {
            quoted = !quoted;
            in_word = true;
        } else if (c == ' ' && !quoted) {
            if (in_word) out.push_back(word);
            word.clear();
            in_word = false;
        } else {
            word += c;
            in_word = true;
        }
    }
    if (in_word) out.push_back(word);
    return out;
}

struct Outcome {
    bool timed_out = false;
    int signal = 0;  // the signal that ended it, or 0
    int code = -1;
};

/// Runs ILLUM_EXE with `args` in `dir`, stdin from /dev/null, stdout and stderr to files.
Outcome run_illum(const fs::path& dir, const std::vector<std::string>& args, const fs::path& out,
                  const fs::path& err) {
    std::vector<std::string> argv_strings = {ILLUM_EXE};
    argv_strings.insert(argv_strings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& s : argv_strings) argv.push_back(s.data());
    argv.push_back(nullptr);

    pid_t pid = fork();
    if (pid == 0) {
        int in = open("/dev/null", O_RDONLY);
        int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (in < 0 || o < 0 || e < 0 || chdir(dir.c_str()) != 0) _exit(126);
        dup2(in, 0);
        dup2(o, 1);
        dup2(e, 2);
        execv(ILLUM_EXE, argv.data());
        _exit(127);
    }
    Outcome outcome;
    if (pid < 0) return outcome;
    auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(time_guard_seconds);
    int status = 0;
    for (;;) {
        pid_t done = waitpid(pid, &status, WNOHANG);
        if (done == pid) break;
        if (std::chrono::steady_clock::now() > deadline) {
            outcome.timed_out = true;
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (WIFSIGNALED(status)) outcome.signal = WTERMSIG(status);
    if (WIFEXITED(status)) outcome.code = WEXITSTATUS(status);
    return outcome;
}

/// What is in a folder: each entry's relative path, with its kind and (for a file) its bytes'
/// size and hash, so that a changed, added or removed file shows.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
    std::map<std::string, std::string> entries;
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
        std::string key = e.path().lexically_relative(dir).string();  // links not followed
        if (e.is_symlink()) {
            entries[key] = "symlink";
        } else if (e.is_directory()) {
            entries[key] = "folder";
        } else if (e.is_regular_file()) {
            std::string bytes = read_file(e.path());
            entries[key] = "file of " + std::to_string(bytes.size()) + " bytes, hash " +
                           std::to_string(std::hash<std::string>{}(bytes));
        } else {
            entries[key] = "other";
        }
    }
    return entries;
}

/// The value of -o / --output, or empty.
std::string output_of(const std::vector<std::string>& args) {
    for (size_t i = 0; i + 1 < args.size(); ++i) {
        if (args[i] == "-o" || args[i] == "--output") return args[i + 1];
    }
    return {};
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, EndsAsTheTableSays) {
    const Case& c = GetParam();
    const fs::path root = fs::path(ILLUM_TEST_OUTPUT_DIR) / "bad_inputs" / c.id;
    const fs::path dir = root / "folder";
    fs::remove_all(root);
    fs::create_directories(dir);

    std::ofstream(dir / "ok.toml", std::ios::binary) << c.ok_scene;
    auto make = [&](const FileSpec& f) {
        fs::create_directories((dir / f.name).parent_path());
        if (f.dir) {
            fs::create_directories(dir / f.name);
        } else if (f.fifo) {
            EXPECT_EQ(mkfifo((dir / f.name).c_str(), 0644), 0) << f.name;
        } else if (!f.symlink.empty()) {
            fs::create_symlink(f.symlink, dir / f.name);
        } else {
            std::ofstream(dir / f.name, std::ios::binary) << f.contents(dir);
        }
    };
    for (const FileSpec& f : c.files) {
        if (f.from.empty()) make(f);
    }
    if (!c.before.empty()) {
        // A first run that makes what the case needs (a render state); it must succeed.
        const Outcome r = run_illum(dir, split_args(c.before), root / "before-stdout.txt",
                                    root / "before-stderr.txt");
        ASSERT_TRUE(!r.timed_out && r.signal == 0 && r.code == 0)
            << "before: illum " << c.before << " ended with code " << r.code << ", signal "
            << r.signal << "\nstderr:\n"
            << read_file(root / "before-stderr.txt");
    }
    for (const FileSpec& f : c.files) {
        if (!f.from.empty()) make(f);
    }
    ASSERT_FALSE(HasFailure());
    const std::vector<std::string> args = split_args(c.args);
    const std::string output = output_of(args);
    // A failed command must leave an existing output alone: give it one to leave alone.
    if (c.exit != 0 && !output.empty()) {
        fs::path p = dir / output;
        std::error_code ec;
        if (!fs::exists(p, ec) && fs::is_directory(p.parent_path(), ec)) {
            std::ofstream(p, std::ios::binary) << precious;
        }
    }
    const auto before = snapshot(dir);

    const Outcome r = run_illum(dir, args, root / "stdout.txt", root / "stderr.txt");
    const std::string shown = "illum " + c.args;
    ASSERT_FALSE(r.timed_out) << shown << ": still running after " << time_guard_seconds << " s";
    ASSERT_EQ(r.signal, 0) << shown << ": killed by signal " << r.signal << " ("
                           << strsignal(r.signal) << ")";
    const uintmax_t err_size = fs::file_size(root / "stderr.txt");
    ASSERT_LT(err_size, max_output_bytes) << shown << ": " << err_size << " bytes on stderr";
    const uintmax_t out_size = fs::file_size(root / "stdout.txt");
    ASSERT_LT(out_size, max_output_bytes) << shown << ": " << out_size << " bytes on stdout";
    const std::string err = read_file(root / "stderr.txt");
    EXPECT_EQ(r.code, c.exit) << shown << "\nstderr:\n" << err;
    for (const std::string& excerpt : c.also) {
        EXPECT_NE(err.find(excerpt), std::string::npos)
            << shown << "\nstderr lacks: " << excerpt << "\nstderr:\n"
            << err;
    }
    if (c.on_stdout) {
        const std::string out = read_file(root / "stdout.txt");
        EXPECT_NE(out.find(c.message), std::string::npos)
            << shown << "\nstdout lacks: " << c.message << "\nstdout:\n"
            << out;
    } else {
        EXPECT_NE(err.find(c.message), std::string::npos)
            << shown << "\nstderr lacks: " << c.message << "\nstderr:\n"
            << err;
    }

    auto after = snapshot(dir);
    if (c.exit == 0) {
        // A success writes its output, if it has -o (and what the case says it creates),
        // nothing else: no temporary file.
        if (!output.empty()) {
            EXPECT_TRUE(after.count(output)) << shown << ": no output " << output;
            after.erase(output);
        }
        for (const std::string& name : c.creates) {
            EXPECT_TRUE(after.count(name)) << shown << ": did not create " << name;
            after.erase(name);
        }
    }
    for (const auto& [name, what] : after) {
        auto was = before.find(name);
        if (was == before.end()) {
            ADD_FAILURE() << shown << ": left " << name << " (" << what << ")";
        } else if (was->second != what) {
            ADD_FAILURE() << shown << ": changed " << name << ": " << was->second << " -> " << what;
        }
    }
    for (const auto& [name, what] : before) {
        bool written =
            c.exit == 0 && (name == output ||
                            std::find(c.creates.begin(), c.creates.end(), name) != c.creates.end());
        EXPECT_TRUE(after.count(name) || written) << shown << ": removed " << name;
    }
    if (!HasFailure()) fs::remove_all(root);  // some cases' files are large
}

INSTANTIATE_TEST_SUITE_P(Table, BadInput, ::testing::ValuesIn(cases_or_none()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                             std::string name = info.param.id;
                             for (char& ch : name) {
                                 if (ch == '-') ch = '_';
                             }
                             return name;
                         });

}  // namespace
}  // namespace illum
