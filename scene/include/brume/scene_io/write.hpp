// brume/scene_io/write.hpp - the JSON form of a brume::scene, written from the schema
// (brume/scene_schema.hpp): every key of the scene's chosen parts, in the schema's order.
#pragma once

#include <string>
#include <vector>

#include <brume/scene.hpp>

namespace brume::scene_io {

/// The scene file of `s` (docs/scenes.md): every key of its chosen variants and present parts,
/// defaults included, a grid's densities inline as "data". parse_scene reads it back to a scene
/// equal to `s` (tests/scene/test_write.cpp holds every example to it).
std::string write_scene(const scenes::scene& s);

/// The keys `paths` of `s` alone ("march.steps", "light.sun.shadow_steps"), nested in their
/// objects, as the members of a scene file's top-level object, each on one line, separated by
/// ",\n", in the order the paths are given: a fragment to paste into a scene file. A path
/// `s` has no value for is left out.
std::string write_scene_keys(const scenes::scene& s, const std::vector<std::string>& paths);

}  // namespace brume::scene_io
