#pragma once
/// \file body_regions.hpp
/// The body regions of a fit report, defined on the body model's skin from its measurement
/// levels (measurements.hpp), body-part labels and joints. Each skin vertex is in at most one:
///  - bust: torso vertices within ±4 cm of the bust level;
///  - waist: torso vertices within ±4 cm of the waist level;
///  - hips: torso and leg vertices within ±5 cm of the hip level;
///  - shoulders: torso and arm vertices within 8 cm of a shoulder joint and above the joint's
///    height less 2 cm (the shoulder cap and the top of the shoulder);
///  - upper arms: arm vertices between 30 % and 100 % of the way from the shoulder joint to the
///    elbow joint (projected on that bone), i.e. below the shoulder cap and above the elbow.
/// Where two definitions overlap the earlier in the order shoulders, upper arms, bust, waist,
/// hips wins. The bands are the ISO 8559-1 girth levels widened by a hand's breadth, so that a
/// garment's gap is averaged over the cloth a tape measure at that level would touch.
#include "vfit/body/body_model.hpp"
#include "vfit/body/measurements.hpp"

#include <array>
#include <vector>

namespace vfit::body {

enum class Region : int { Bust = 0, Waist = 1, Hips = 2, Shoulders = 3, UpperArms = 4 };
inline constexpr int kBodyRegions = 5;
inline constexpr std::array<Region, kBodyRegions> kAllBodyRegions = {Region::Bust, Region::Waist, Region::Hips,
                                                                    Region::Shoulders, Region::UpperArms};
/// "bust", "waist", "hips", "shoulders", "upper_arms".
const char* to_string(Region r);

/// Per skin vertex its Region as an int, or -1 outside every region.
std::vector<int> body_regions(const Body& body, const Measurements& m, const BodyModel& model = BodyModel::shipped());

}  // namespace vfit::body
