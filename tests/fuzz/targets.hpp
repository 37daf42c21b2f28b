// The fuzz targets: what each libFuzzer harness runs on one input. They live
// apart from libFuzzer so that the normal test suite replays the committed
// corpus and every past finding through the same code (test_fuzz_corpus.cpp).
//
// A target returns normally when geograsp handled the input: a result, or one
// of its own exceptions (geograsp::Error) with a message. Anything else, a
// crash, a sanitizer report, a foreign exception or a broken promise about the
// result (a NaN in a grasp), is a finding: the target throws FuzzFinding or
// the process dies.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <nlohmann/json.hpp>
#include <string>

#include "geograsp/pipeline.hpp"

namespace fuzz {

struct FuzzFinding : std::logic_error {
  using std::logic_error::logic_error;
};

void pcd(const std::uint8_t* data, std::size_t size);        ///< the PCD reader
void ply(const std::uint8_t* data, std::size_t size);        ///< the PLY reader
void config(const std::uint8_t* data, std::size_t size);     ///< a config document, then --set lines
void reference(const std::uint8_t* data, std::size_t size);  ///< the reference-grasp file parser
void grasp(const std::uint8_t* data, std::size_t size);      ///< a small cloud through the whole method
void lzf(const std::uint8_t* data, std::size_t size);        ///< our LZF decoder against liblzf's
void truth(const std::uint8_t* data, std::size_t size);      ///< a truth file, scored against a fixed scene
void manifest(const std::uint8_t* data, std::size_t size);   ///< a batch manifest (.txt or .jsonl)
void pointcloud2(const std::uint8_t* data, std::size_t size);  ///< a serialized PointCloud2, decoded and read
void rosbag(const std::uint8_t* data, std::size_t size);     ///< a ROS 1 bag, scanned, its messages decoded

/// The promises a scene result and its JSON document keep whatever the input:
/// every object with a status other than ok has a message; every number of a
/// grasp (contacts, normals, width, rank, palm poses, joints of reachable
/// targets) is finite, and the document holds no null there. Throws FuzzFinding.
void check_scene(const geograsp::SceneResult& result, const nlohmann::json& document);

/// The target of a harness name ("pcd", ...); nullptr when unknown.
using Target = void (*)(const std::uint8_t*, std::size_t);
Target target(const std::string& name);

}  // namespace fuzz
