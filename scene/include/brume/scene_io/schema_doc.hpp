// brume/scene_io/schema_doc.hpp - the key tables of docs/scenes.md, generated from the schema
// (brume/scene_schema.hpp) so that the docs say what the loader reads.
#pragma once

#include <string>

namespace brume::scene_io {

/// `doc` (the text of docs/scenes.md) with every generated block made current: the text
/// between "<!-- scene-keys: SECTION[:VARIANT] -->" and "<!-- scene-keys: end -->" becomes
/// the table of that object's keys ("top" the top level; VARIANT "*" every variant's, each
/// marked; "light" includes "light.sun"), and between "<!-- scene-keys: fixed -->" and the end
/// marker, the list of numeric keys that are never tweakable, with the reason. Throws
/// std::invalid_argument for a marker that names no object of the schema.
std::string update_scene_doc(const std::string& doc);

}  // namespace brume::scene_io
