// The subcommands of `illum`, one source file each.
#pragma once

#include "common.h"

#include <CLI/CLI.hpp>

namespace illum::cli {

/// `illum render SCENE [-o OUT] [overrides]`: render_command.cpp.
Command add_render_command(CLI::App& parent);
/// `illum explain SCENE --pixel X,Y [--json] [overrides]`: explain_command.cpp.
Command add_explain_command(CLI::App& parent);
/// `illum compare SCENE --vary KEY=V1,V2,... [--diff] [-o OUT] [overrides]`: compare_command.cpp.
Command add_compare_command(CLI::App& parent);
/// `illum metrics TEST REF [--json] [--epsilon E]`: metrics_command.cpp.
Command add_metrics_command(CLI::App& parent);

}  // namespace illum::cli
