// The `illum` command: parses the command line (CLI11), runs one subcommand and turns errors
// into messages on stderr and exit codes. The library throws; only this file catches.
#include "commands.h"
#include "common.h"
#include "core/error.h"
#include "interrupt.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <csignal>
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    using namespace illum::cli;
    // A write past `ulimit -f` or into a closed pipe then fails with EFBIG or EPIPE, which the
    // writer reports (removing its temporary file), instead of killing the process mid-write.
    std::signal(SIGXFSZ, SIG_IGN);
    std::signal(SIGPIPE, SIG_IGN);

    CLI::App app{"illum: a renderer for the classic illumination and shading models", "illum"};
    app.set_version_flag("--version", ILLUM_VERSION);
    app.require_subcommand(1);
    std::vector<Command> commands = {add_render_command(app), add_explain_command(app)};
    commands.push_back(add_compare_command(app));
    commands.push_back(add_metrics_command(app));

    // CLI11 would report an unknown subcommand as a missing one; name it and the valid ones.
    if (argc > 1 && argv[1][0] != '-') {
        std::string name = argv[1];
        bool known = false;
        std::string names;
        for (const Command& c : commands) {
            known = known || c.app->get_name() == name;
            names += (names.empty() ? "" : ", ") + c.app->get_name();
        }
        if (!known) {
            fmt::print(stderr,
                       "illum: unknown command \"{}\"; expected one of: {}\n"
                       "Run with --help for more information.\n",
                       name, names);
            return exit_usage;
        }
    }

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version come here too, with exit code 0 (CLI11 prints them to stdout).
        int code = app.exit(e);
        return code == 0 ? exit_ok : exit_usage;
    }

    try {
        for (const Command& c : commands) {
            if (c.app->parsed()) c.run();
        }
        return exit_ok;
    } catch (const Interrupted& e) {
        fmt::print(stderr, "illum: {}\n", e.what());
        return exit_interrupted;
    } catch (const UsageError& e) {
        fmt::print(stderr, "illum: usage error: {}\nRun with --help for more information.\n",
                   e.what());
        return exit_usage;
    } catch (const illum::InputError& e) {
        // Already in compiler format: "file:line:col: error: ...", with excerpt and caret.
        fmt::print(stderr, "{}\n", e.what());
        return exit_input;
    } catch (const std::bad_alloc&) {
        // Every stage that allocates much says what it was building (while_building); this is
        // what remains.
        fmt::print(stderr, "illum: error: out of memory\n");
        return exit_input;
    } catch (const illum::IoError& e) {
        fmt::print(stderr, "illum: error: {}\n", e.what());
        return exit_input;
    } catch (const std::exception& e) {
        fmt::print(stderr, "illum: error: {}\n", e.what());
        return exit_input;
    }
}
