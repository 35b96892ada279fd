#pragma once
/// \file drape_dataset.hpp
/// Training drapes at scale: one garment size draped (sim::drape) on every body of a body
/// dataset folder (`vfit bodies`), in parallel across cores, resumable and shardable.
///
/// Folder layout (`<out>/`):
///   garment.json            pattern, size, mesh resolution, fabric, vertex / face counts, version,
///                           mode (continuation or from_scratch)
///   reference/garment.npy   float64 #Vc×3, m: the reference drape on the model's default body, at
///   reference/garment.json  the continued mesh, computed once (with its parameters)
///   faces.npy               int32 #F×3, the garment topology shared by every drape
///   drapes/<id>.npy         float64 #V×3, m, the draped garment on body <id> (only if it ran)
///   drapes/<id>.json        that drape's record: status, reason, times, seam gap, penetrations
///   summary.json / .md      one row per body (written by `assemble_drape_dataset`)
///   positions.npy           float64 N×#V×3 of the usable drapes, in index.json order
///   bodies.npy              float64 N×#Vb×3 of their bodies
///   index.json              id, split, size class, status of each row of positions.npy
/// A drape is usable ("ok") when it ran to rest, with at most `accept_penetrating` (default 0)
/// vertices inside the body, at most `accept_edges_through` (default 0) garment edges through the
/// body surface (sim::count_edges_through: a body feature through a triangle with every vertex
/// outside) and every seam gap within `accept_seam_gap`; any other drape is listed with its status
/// and reason and excluded.
/// Every file is written atomically; a rerun skips bodies whose record exists (so an
/// interrupted run resumes), and `--shard K/N` runs bodies K, K+N, K+2N … only, so N jobs of a
/// cluster array can share one output folder (or separate ones, joined by `merge_drape_datasets`).
#include "vfit/core/json_fields.hpp"
#include "vfit/sim/continuation.hpp"
#include "vfit/sim/drape.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace vfit::pipeline {

struct DatasetOptions {
  std::filesystem::path pattern;  ///< pattern file
  std::string size;               ///< garment size; empty: the pattern's default
  std::filesystem::path bodies;   ///< body dataset folder (manifest.json)
  std::filesystem::path output;
  double edge_length = 0;         ///< m, garment mesh resolution; 0: the pattern's default
  int shard = 0, shards = 1;      ///< run only bodies with index % shards == shard
  int threads = 0;                ///< parallel drapes; 0: one per core
  bool retry_failed = false;      ///< rerun bodies whose earlier drape failed
  std::vector<std::string> only;  ///< restrict to these body ids (empty: all)
  double accept_seam_gap = 0.002; ///< m, largest seam gap of a usable drape
  int accept_penetrating = 0;     ///< most garment vertices inside the body in a usable drape
  int accept_edges_through = 0;   ///< most garment edges through the body in a usable drape
  /// Sew and drape every body from scratch (the old way; chaotic in the body) instead of by
  /// shape continuation from the reference drape (sim/continuation.hpp, the default).
  bool from_scratch = false;
  /// The body the reference drape is made on: the id of a body of the dataset, or empty for the
  /// model's default body. Part of the folder's identity (garment.json): every drape of a folder
  /// continues from the same reference.
  std::string reference_body;
  sim::DrapeOptions drape;
};

/// One body's drape record (drapes/<id>.json).
struct DrapeRecord {
  std::string id, split, size_class;
  std::string status;  ///< ok, not_at_rest, seams_open, penetrating, edges_through, failed
  std::string reason;  ///< empty for ok
  double wall_time = 0, max_seam_gap = 0;  ///< s, m
  double window_speed = 0;                 ///< m/s, net motion over the last rest window (99.5 % quantile; of the fine relaxation when draped coarse to fine)
  int penetrations = 0, steps = 0;
  int edges_through = 0;         ///< garment edges through the body (sim::count_edges_through)
  int self_intersections = 0;    ///< intersecting triangle pairs of the drape (sim::count_self_intersections; −1: not recorded)
  /// Largest static residual of the final drape, vertex weights: after the Newton finish (with
  /// its stiffer contact), or of the relaxed state where the finish is skipped for the mesh's size
  /// (DrapeResult::final_residual); -1: neither (finish off).
  double static_residual = -1;
  bool usable() const { return status == "ok"; }
};

/// Whether a drape is usable under `options`' acceptance thresholds: ("ok", "") or the first
/// failed check's status (not_at_rest, penetrating, edges_through, seams_open) and a reason with
/// the measured figure, in that order.
std::pair<std::string, std::string> judge_drape(const sim::DrapeResult& drape, const DatasetOptions& options);

struct DatasetRun {
  int total = 0;     ///< bodies in this shard
  int skipped = 0;   ///< already done (resumed)
  int ran = 0;
  std::vector<DrapeRecord> records;  ///< every body of this shard, manifest order
};

/// The reference drape of a dataset folder: read from `<dir>/reference/` when present (the
/// folder's garment.json already pins the garment, resolution, schedule and reference body), else
/// made on the reference body and written there. `bodies` and `reference_body`: the body dataset
/// and the id of the reference body in it (DatasetOptions::reference_body); empty: the model's
/// default body. A cached reference made on another body is refused (InputError).
sim::DrapeReference dataset_reference(const std::filesystem::path& dir, const sim::Garment& garment,
                                      const sim::DrapeOptions& options, const std::filesystem::path& bodies = {},
                                      const std::string& reference_body = {});

/// Drapes every body of the shard that has no record yet. `progress(done, total, record)` is
/// called once before the first drape with `record == nullptr` and `done` = the bodies already
/// finished, then (from worker threads, serialised) after each drape.
DatasetRun run_drape_dataset(const DatasetOptions& options,
                             const std::function<void(int, int, const DrapeRecord*)>& progress = {});

/// Writes summary.json / summary.md, positions.npy, bodies.npy and index.json from the drape
/// records in `dir` (which must cover every body of the manifest). Throws Error listing the
/// missing bodies otherwise. Returns the records in manifest order.
std::vector<DrapeRecord> assemble_drape_dataset(const std::filesystem::path& dir);

/// Copies the drapes of shard folders `inputs` (same garment.json) into `output`, then assembles.
std::vector<DrapeRecord> merge_drape_datasets(const std::vector<std::filesystem::path>& inputs,
                                              const std::filesystem::path& output);

/// An assembled dataset in memory.
struct DrapeDataset {
  nlohmann::json garment;            ///< garment.json
  std::vector<DrapeRecord> rows;     ///< usable drapes, in row order
  Eigen::MatrixXd garments;          ///< N × 3#V (x0 y0 z0 x1 …), m
  Eigen::MatrixXd bodies;            ///< N × 3#Vb, m
  RowMatrixX3i faces;
  std::vector<int> rows_of(const std::string& split) const;
  /// Row `i` of `bodies` / `garments` as a #V×3 position matrix (a copy; the matrices are
  /// column-major, so a row is not contiguous).
  RowMatrixX3d body(int i) const;
  RowMatrixX3d drape(int i) const;
};

/// Reads an assembled folder; throws InputError naming the file for a missing or inconsistent one.
DrapeDataset read_drape_dataset(const std::filesystem::path& dir);

nlohmann::json to_json(const DrapeRecord& r);
/// Limits a dataset's files are checked against before anything is allocated for them.
inline constexpr int kMaxGarmentVertices = 2000000;
inline constexpr std::size_t kMaxDatasetRows = 1000000;
/// One drape record (drapes/<id>.json, a row of summary.json), every field checked
/// (json_fields.hpp): "FILE: FIELD = VALUE: allowed ...".
DrapeRecord drape_record_from_json(const JsonFields& j);
DrapeRecord drape_record_from_json(const nlohmann::json& j);

}  // namespace vfit::pipeline
