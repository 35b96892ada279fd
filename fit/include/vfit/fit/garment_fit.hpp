#pragma once
/// \file garment_fit.hpp
/// How one draped garment fits one body: ease, strain and pressure per region, and lengths.
///
/// - Ease: the signed distance from each garment vertex to the body surface (negative inside),
///   mm: sleeve vertices (GarmentRest::feature) to the arms, the others to the rest of the body
///   (so that the cloth at the sides of a loose top measures its gap to the torso, not to the
///   arm hanging beside it); where the nearest point of that part is on its cut (at the armpit or
///   the shoulder, where a part's surface is open), the whole skin is used. A vertex is in the
///   body region of its nearest skin vertex (fit_body.hpp), the hem region is the garment's hem.
///   Per region: mean and minimum.
/// - Strain (strain.hpp): per region, over the faces with at least two vertices in it: the
///   area-weighted mean, the 95th percentile and the maximum of the stretch (the larger of warp
///   and weft), the area-weighted mean of the weft stretch max(weft, 0), and the 95th percentiles
///   of warp, weft and |shear|, %. Every panel of the shipped patterns has its grain along the
///   body's length, so the weft runs around the body: that mean is the region's girth stretch,
///   which the labels use (the warp carries the garment's own weight from the shoulders in every
///   size). Compressed cloth counts as 0: it buckles into folds rather than shortening (tension-
///   field theory, as for the tension), and a smooth learned garment shows as compression the
///   folds that the simulator resolves (with the signed mean the learned girth stretch was off by
///   1.1–1.7 points, with the stretch-only mean 0.3–0.7).
/// - Pressure, where the garment touches the body (ease below `contact_gap`): Laplace's law for a
///   membrane on a curved support, p = S : C = Σ T_i κ_i (the garment's tension tensor S of
///   strain.hpp, averaged over the vertex's faces, contracted with the body's curvature tensor C
///   at the nearest skin vertex, body_curvature.hpp), clamped at 0 (cloth cannot pull the skin);
///   kPa. Per region: the mean (what the labels use: comfort studies measure a band's pressure
///   over its contact), p95 and maximum over its contact vertices, and the share in contact.
/// - Length: the hem's mean height relative to the hip level and the knees, cm (negative:
///   below); each sleeve end's mean distance above its elbow along the shoulder–elbow line, cm.
#include "vfit/core/garment_rest.hpp"
#include "vfit/fit/fit_body.hpp"
#include "vfit/refine/body_proximity.hpp"

#include <array>
#include <memory>
#include <optional>
#include <string>

namespace vfit::fit {

/// The fit regions: the five body regions (body::Region, same numbers) and the hem.
enum class FitRegion : int { Bust = 0, Waist = 1, Hips = 2, Shoulders = 3, UpperArms = 4, Hem = 5 };
inline constexpr int kFitRegions = 6;
const char* to_string(FitRegion r);
/// "Bust", "Waist", … for tables.
const char* title(FitRegion r);

struct RegionFit {
  int vertices = 0;                          ///< garment vertices in the region
  double ease_mean_mm = 0, ease_min_mm = 0;
  double stretch_mean_pct = 0;               ///< area-weighted mean of the stretch over the region's faces
  double weft_mean_pct = 0;                  ///< area-weighted mean of the weft stretch (max(weft, 0)): the girth stretch the labels use
  double stretch_p95_pct = 0, stretch_max_pct = 0;
  double warp_p95_pct = 0, weft_p95_pct = 0, shear_p95_pct = 0;
  double contact_fraction = 0;               ///< share of the region's vertices in contact
  double pressure_mean_kpa = 0, pressure_p95_kpa = 0, pressure_max_kpa = 0;
};

struct LengthFit {
  double hem_height_m = 0;
  double hem_below_hips_cm = 0;   ///< hip level − hem height (positive: the hem is below the hips)
  double hem_below_knee_cm = 0;   ///< knee level − hem height
  std::array<std::optional<double>, 2> sleeve_above_elbow_cm;  ///< left, right; none without sleeves
};

struct GarmentFit {
  std::array<std::optional<RegionFit>, kFitRegions> regions;  ///< none where the garment has too few vertices
  LengthFit length;
  Eigen::VectorXd ease_mm, stretch_pct, pressure_kpa;  ///< per garment vertex
};

struct FitOptions {
  double contact_gap = 0.005;   ///< m: a vertex closer than this to the body is in contact (refinement clearance 3 mm + 2 mm)
  int min_region_vertices = 5;  ///< fewer garment vertices in a region: the region is not reported
};

/// One garment's nearest-skin-vertex hints, kept by the caller from one body to the next (one per
/// garment size): a measure walks from them over the skin instead of seeding every vertex with a
/// k-d tree search (which also builds the trees, once per body).
struct MeasureHints {
  std::vector<int> torso, arms;  ///< per garment vertex off / on the sleeves, in vertex order
};

/// Measures garments on bodies of one topology: build once, `set_body` per body, `measure` per
/// garment size (the body's curvature is estimated once per skin vertex that a garment touches).
class FitMeasurer {
public:
  explicit FitMeasurer(const RowMatrixX3i& body_faces, FitOptions options = {});
  /// The same, then set_body(body).
  explicit FitMeasurer(FitBody body, FitOptions options = {});
  /// Throws InputError for a body of another topology, non-finite positions or missing labels.
  void set_body(FitBody body);
  /// Throws InputError when X has another vertex count than `rest` or is not finite, or when
  /// the rest shape is missing (a rule of an older version).
  /// `hints` (optional, per garment): read and updated, see MeasureHints; the result can differ only
  /// where a walk from them ends in another local minimum of the vertex distance.
  GarmentFit measure(const RowMatrixX3d& X, const RowMatrixX3i& F, const GarmentRest& rest, MeasureHints* hints = nullptr);
  /// The same with the strain (and so the tension and pressure) taken from `X_strain`, the
  /// garment before its interpenetration removal: the removal pushes single vertices out of the
  /// body, a local correction whose added stretch the cloth would not carry (it would slide).
  GarmentFit measure(const RowMatrixX3d& X, const RowMatrixX3d& X_strain, const RowMatrixX3i& F, const GarmentRest& rest,
                     MeasureHints* hints = nullptr);
  const FitBody& body() const { return m_body; }
  /// The skin's surface quantities of the body set last (normals, cull radii), for refiners of
  /// the same topology to share (refine::Refiner::refine), or null before the first set_body.
  const std::shared_ptr<const refine::BodySurface>& body_surface() const { return m_prox.body(); }

private:
  /// A part of the skin (the arms, or the rest) as its own surface, for the ease.
  struct Part {
    std::vector<int> to_body;                  ///< part vertex → skin vertex
    std::vector<char> cut;                     ///< part vertex on the cut between the parts (armpit, shoulder)
    std::unique_ptr<refine::BodyProximity> prox;
  };
  FitBody m_body;
  FitOptions m_opt;
  refine::BodyProximity m_prox;  ///< the whole skin: normals and adjacency for the curvature
  std::vector<char> m_arm;       ///< the split the parts were built for
  Part m_torso, m_arms;
  std::vector<Eigen::Matrix3d> m_curvature;  ///< lazily computed per skin vertex
  std::vector<char> m_has_curvature;
};

}  // namespace vfit::fit
