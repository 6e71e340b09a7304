// Nesting limits, checked by a small lexical scan before a third-party parser sees the text.
// toml++ builds and frees its table tree recursively; assimp's glTF reader (rapidjson), its
// Collada, FBX and DirectX readers and its glTF node import all recurse once per level. A
// 100 KB file nested 50,000 deep overflows the stack inside them (SIGSEGV), so the depth is
// refused here first, as an InputError at file:line:column naming what is too deep and the
// limit. One place for these limits; docs/scene-format.md and docs/import.md state them.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace illum::io {

/// Deepest nesting read from a text file: a scene file's table headers, dotted keys, arrays
/// and inline tables together; a glTF file's JSON arrays and objects; a Collada (XML) file's
/// elements; a text FBX or DirectX file's { } blocks. 256 is toml++'s own limit for nested
/// arrays and inline tables (TOML_MAX_NESTED_VALUES), far above real files (scene files nest
/// 4 levels, glTF JSON about 8, a Collada skeleton a few dozen), and small enough for any
/// thread's stack (the files, 50,000 and 200,000 levels deep, overflow 8 MB).
inline constexpr int max_nesting_depth = 256;

/// Deepest glTF node hierarchy (a node's children's children ...), which glTF writes as
/// indices rather than nesting, and deepest aiNode tree illum walks. assimp imports the
/// hierarchy recursively (measured: a chain of 5,000 nodes imports, one of 20,000 overflows
/// the 8 MB stack); real rigs and CAD assemblies are well under 100 deep.
inline constexpr int max_node_depth = 1024;

/// Throws InputError at the first table header part, key part, array or inline table of the
/// TOML `text` that is nested deeper than max_nesting_depth levels. Strings and comments are
/// skipped as TOML reads them; text that is not valid TOML is left to the TOML parser.
void check_toml_nesting(std::string_view text, const std::string& source_name);

/// Checks a model file before assimp reads it, by what the file holds: JSON (.gltf) and the
/// JSON chunk of a binary glTF (.glb) against max_nesting_depth, and their node hierarchy
/// against max_node_depth, a cycle, or a node that is the child of several nodes (which
/// glTF forbids and assimp would copy once per path: exponentially many), and its buffers,
/// buffer views and accessors against each other (each inside what it reads, valid component
/// types: assimp 5.2 trusts them and crashes or overruns otherwise); XML (Collada and
/// other XML formats); text FBX and text DirectX .x { } blocks. Throws InputError at the
/// place in the file; other files and formats pass unchecked.
void check_model_nesting(const std::filesystem::path& path);

}  // namespace illum::io
