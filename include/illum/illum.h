// illum as a library: load, edit and render a scene, and write the image.
//
//   #include <illum/illum.h>
//
//   illum::scene::Scene s = illum::io::load_any_scene("room.toml").scene;  // or an OBJ, glTF
//   s.render.shading = illum::scene::ShadingMode::Gouraud;                  // a plain value
//   illum::render::RenderResult r = illum::render::render(s, illum::render::Renderer::Path);
//   illum::io::write_image(r.image, "room.png", s.image.encoding);
//
// With CMake: find_package(illum CONFIG REQUIRED) and target_link_libraries(app illum::illum).
//
// What this header brings:
//   io::load_any_scene            a scene file (TOML) or a model file as a scene (io/load_any.h)
//   io::load_scene, parse_scene   scene files from a path or from text (io/scene_toml.h)
//   io::KeyOverride, parse_scene_with, load_scene_with
//                                 set keys ("material.red.shininess" = 50) through the same
//                                 checks as the file's own values
//   scene::Scene                  the scene: camera, image, render settings, lights,
//                                 materials, objects (scene/scene.h), a plain value to edit
//   render::render                one entry point for the rasterizer, the Whitted tracer and
//                                 the path tracer (render/render.h)
//   raster::explain_pixel         how one pixel's colour is computed (raster/explain.h)
//   io::write_image, read_image   PNG, PFM, EXR, written atomically (io/image_io.h)
//   io::to_toml, save_scene       a scene back as a scene file (io/scene_write.h)
//   image::rmse, psnr, ...        comparing images (image/metrics.h)
// Errors in input are exceptions (core/error.h): InputError (with file:line:column for each
// problem), IoError, scene::MemoryLimitError; the library never exits the process.
#pragma once

#include "core/error.h"
#include "illum/version.h"  // ILLUM_VERSION_MAJOR, _MINOR, _PATCH and ILLUM_VERSION_STRING
#include "image/image.h"
#include "image/metrics.h"
#include "io/image_io.h"
#include "io/load_any.h"
#include "io/scene_toml.h"
#include "io/scene_write.h"
#include "raster/explain.h"
#include "render/render.h"
#include "scene/scene.h"
