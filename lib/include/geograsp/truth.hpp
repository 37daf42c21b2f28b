// Scoring against ground truth: when CLOUD.truth.json (written by
// geograsp-synth) sits beside a cloud, each object is matched to a true object
// by label overlap and its best grasp is checked against the true shape.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "geograsp/cloud.hpp"
#include "geograsp/pipeline.hpp"
#include "geograsp/settings.hpp"

namespace geograsp {

/// scene.pcd -> scene.truth.json (same folder).
std::string truth_path_for(const std::string& cloud_path);

/// The truth block of a cloud's document: {"file", "objects": [per true object:
/// label, name, category, matched_object, iou, recalled, success], "recall",
/// "success_rate", "per_object": [per found object: the details of its best
/// grasp]}. Throws InputError when the truth file cannot be used.
nlohmann::json score_against_truth(const std::string& truth_path, const Cloud& cloud, const SceneResult& result,
                                   const Settings& settings);

}  // namespace geograsp
