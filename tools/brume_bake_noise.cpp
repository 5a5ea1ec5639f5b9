// brume-bake-noise - samples a noise scene's density on a grid and writes it as a NRRD file
// (uint8, raw), the density grid examples/scenes/cloud.json ships (cloud.nrrd).
//
//   brume-bake-noise SCENE.json -o OUT.nrrd [--size N]
//
// The density is brume::scenes::scene_density of the scene (its noise medium, float) at the
// centres of N×N×N voxels of the medium's box (N = 40 by default), stored as
// v = round(255·ρ/ρ_max); the density_scale that restores ρ, ρ_max, is printed for the grid
// scene. Deterministic: the same scene gives the same bytes (a CTest compares the shipped
// file with a fresh bake). Exit status 2 on a usage, scene or I/O error.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <brume/grid.hpp>
#include <brume/io/file.hpp>
#include <brume/scene_io/load.hpp>
#include <brume/scene_render.hpp>

#include "cli.hpp"

namespace sc = brume::scenes;

int main(int argc, char** argv) {
    CLI::App app{"brume-bake-noise: a noise scene's density as a uint8 NRRD grid",
                 "brume-bake-noise"};
    std::string scene_file, out;
    int size = 40;
    app.add_option("scene", scene_file, "a scene file whose medium is \"noise\"")->required();
    app.add_option("-o,--output", out, "the .nrrd file to write")
        ->required()
        ->check(brume::tools::non_empty_path);
    app.add_option("--size", size, "voxels per axis (default 40)")
        ->check(brume::tools::integer_in(2, 512));
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return brume::tools::report_parse_error(app, e);
    }
    try {
        const sc::scene s = brume::scene_io::load_scene(scene_file);
        const auto* noise = std::get_if<sc::noise_cloud>(&s.medium);
        if (!noise)
            throw std::runtime_error(scene_file + ": medium.type must be \"noise\" to bake it");
        const auto v = sc::bind_values<float>(s, sc::literal_source<float>{});
        const auto w = sc::bind_switches<float>(s, sc::literal_source<float>{});
        auto no_grid = [](const glm::vec3&, const glm::vec3&, const glm::vec3&) { return 0.0f; };
        const glm::dvec3 lo = noise->bounds.min, hi = noise->bounds.max;
        std::vector<float> rho(std::size_t(size) * size * size);
        for (int k = 0; k < size; ++k)
            for (int j = 0; j < size; ++j)
                for (int i = 0; i < size; ++i) {
                    const glm::dvec3 t((i + 0.5) / size, (j + 0.5) / size, (k + 0.5) / size);
                    const glm::vec3 p(lo + (hi - lo) * t);
                    rho[(std::size_t(k) * size + j) * size + i] =
                        sc::scene_density<float>(w, v, p, no_grid);
                }
        const float top = *std::max_element(rho.begin(), rho.end());
        if (!(top > 0.0f))
            throw std::runtime_error(scene_file + ": the noise density is 0 everywhere in its box");
        std::string bytes =
            "NRRD0004\n# brume-bake-noise: the density of " +
            std::filesystem::path(scene_file).filename().string() +
            " at voxel centres, v = round(255 * density / " + sc::format_number(double(top)) +
            ")\ntype: uint8\ndimension: 3\nsizes: " + std::to_string(size) + " " +
            std::to_string(size) + " " + std::to_string(size) + "\nencoding: raw\n\n";
        for (float r : rho) bytes += char(brume::unorm8_density(r, top));
        brume::io::write_file(out, bytes);
        std::printf(
            "brume-bake-noise: wrote %s (%d^3 uint8, %zu bytes); density_scale for the grid: %s\n",
            out.c_str(), size, bytes.size(), sc::format_number(double(top)).c_str());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "brume-bake-noise: error: %s\n", e.what());
        return brume::tools::exit_usage;
    }
}
