// Perception, ROS-free (OpenCV, PCL): an RGB image becomes a grid observation or the binary
// detector's bit; a point cloud becomes a 3D voxel observation with core cells; the final
// discrete pose is refined by ICP against the letter's model cloud.
//
// Frames: images and clouds are in the camera's optical frame (REP 103); camera_pose is that
// frame in the table frame. Pixels are rgb8, row-major.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/observation.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/core/shared_options.h"

namespace ape {
namespace perception {

// Colour classes (HSV): the target's hue band; any other saturated colour, or a dark
// surface, is another object; the light, unsaturated rest is the table.
//
// With normalise_illumination, an image's (or a cloud's) colours are first divided, per
// channel, by its reference white: the mean of the brightest tenth of its unsaturated pixels,
// which is the lit table in any view that shows some. That undoes the light's level, the
// exposure and the white balance, so that a table in a cast shadow stays brighter than
// max_table_value_drop and hues keep their band. A reference darker than
// min_reference_value (no lit table in view: a dark obstacle would become white) or from
// fewer than 1 % of the pixels leaves the colours as they are.
struct ColourClasses {
  double target_hue_deg = 0.0;           // red
  double target_hue_tolerance_deg = 20.0;
  double min_saturation = 0.45;          // below: table or grey
  double max_table_value_drop = 0.5;     // grey darker than this share of white: an obstacle
  bool normalise_illumination = true;
  double min_reference_value = 0.5;      // of white
};

enum class PixelClass : uint8_t { kTable = 0, kTarget = 1, kOther = 2 };
// One pixel's class (HSV by OpenCV, hue in degrees, saturation and value in [0, 1]).
PixelClass classifyPixel(uint8_t r, uint8_t g, uint8_t b, const ColourClasses& c);
// The classes of n packed rgb8 pixels (3 n bytes), as classifyPixel() gives them one by one.
std::vector<PixelClass> classifyPixels(const uint8_t* rgb, size_t n, const ColourClasses& c);

// ICP refinement of the final estimate (refineEstimate()).
struct IcpOptions {
  int max_iterations = 100;
  double max_correspondence_m = 0.01;  // pairs farther apart are ignored
  double downsample_leaf_m = 0.002;    // observed points are thinned to one per leaf cube
  int model_samples_per_edge = 20;     // modelCloud() density: samples^2 points per face
  // A correction that moves the object's centroid farther, or turns it more, is discarded
  // (the discrete pose is kept): ICP has then matched the wrong faces.
  double max_correction_m = 0.01;
  double max_correction_deg = 10.0;
  // The fit's inliers: observed points within this distance of the model at the final pose.
  double inlier_distance_m = 0.003;
  // On the table: the correction moves the object along the table and turns it about the
  // vertical only (x, y, yaw); its height, roll and pitch stay the hypothesis's, which an
  // object resting on the table's plane fixes. False: any rigid correction (6 DoF; the
  // paper's configuration).
  bool planar = true;
  // The basin: how far the truth may lie from the discrete estimate, when the object lies off
  // the grid (between the hypotheses). basin_deg > 0: ICP starts from the estimate turned
  // about the vertical through its centroid by every multiple of start_step_deg within
  // +-basin_deg (180: all round; a letter between hypotheses may cover the cells of one
  // turned by more than 90 deg), each run on points thinned twice as much, for a third of
  // the iterations, matching pairs up to twice max_correspondence_m; the start whose result
  // fits best (the most inliers; a nearer start unless another holds 2 % more) is refined as
  // a single start is. The gates then allow max_correction_m + basin_m and
  // max_correction_deg + basin_deg. basin_deg 0: one start and the narrow gates (the paper's
  // grid-aligned setting, config/ape_paper.yaml).
  double basin_deg = 180.0;
  double basin_m = 0.014;  // half a cell's diagonal (0.02 m cells)
  double start_step_deg = 15.0;
};

// Perception's own options. How a cell and a voxel are decided (the cell rules, the
// visibility) are the configuration's shared section (SharedOptions): the models predict with
// the same values.
struct PerceptionOptions {
  ColourClasses colours;
  int min_points_per_quadrant = 1;  // a face quadrant counts as covered at this many points
  int min_points_per_voxel = 3;     // fewer: stray points (edges, noise), the voxel is unseen
  double edge_margin_m = 0.003;     // points this near (along the ray) to two face planes are
                                    // edge points, dropped (about 3 sigma of the depth noise)
  // Flying pixels (flyingPixels()): the target points that ICP fits (targetPoints()) leave
  // out, in an organised cloud, a point whose depth differs from a 4-neighbour's as a surface
  // seen more obliquely than this would; 0: off. (The voxel observation keeps them: its
  // quadrant and edge rules already ignore stray points, and a face seen nearly edge-on
  // needs every pixel it has.)
  double flying_pixel_max_incidence_deg = 80.0;
  // The target points that ICP fits leave out those lower than this above the table (0:
  // none): the table's. Beside a tall object's outline the colour image's registration
  // offset gives the object's colour to pixels whose depth passed its top edge and reached
  // the table a centimetre beyond it, near enough to the model for ICP to pull at them.
  double min_point_height_m = 0.003;
  IcpOptions icp;
  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct RgbImageView {
  int width = 0;
  int height = 0;
  const uint8_t* data = nullptr;  // width * height * 3 bytes
};

// The grid observation (or the binary bit) of an RGB image on shared.grid: each table cell of
// the camera's footprint (exactly visibleCells()) is decided from the pixels whose rays meet
// the table plane z = 0 inside it: object / other_object when that class has the most pixels
// and at least shared.grid_rules.min_cell_share of them, else empty; a cell with fewer than
// grid_rules.min_pixels_per_cell pixels is not reported (core/view_raster.h predicts the same
// without an image). Binary kind: target_seen when at least min_target_pixels pixels that land
// in the footprint are target-coloured. Throws std::invalid_argument when the image is null or
// does not match the intrinsics.
SearchObservation gridObservation(const RgbImageView& image, const Eigen::Isometry3d& camera_pose,
                                  const Intrinsics& K, const SharedOptions& shared,
                                  const PerceptionOptions& options, ObservationKind kind);

struct CloudView {
  const Eigen::Vector3f* points = nullptr;  // optical frame; NaN: no return
  const uint32_t* rgb = nullptr;            // packed 0x00RRGGBB
  size_t size = 0;
};

// The 3D observation of a cloud on shared.grid: a voxel is a core cell (object or other_object, by the
// colour of its points) when one face turned to the camera has points in all four quadrants;
// the voxels the camera sees past the core cells are empty; voxels with points that are not
// core are not reported (soft equality). Candidates and visibility are those of the pose model
// (voxelCandidates(), visibleVoxels() with shared.visibility); a core cell must also pass
// visibleVoxels() with the voxels that have points as occluders, so that perception and the
// model agree on what "seen" means. An organised cloud (K.width * K.height points, row-major)
// reports a voxel empty only when the pixel its centre projects to returned a point beyond
// the centre (seen through); unorganised clouds skip that check. Non-finite points are
// skipped. Throws std::invalid_argument when points or rgb is null while size > 0.
PoseObservation voxelObservation(const CloudView& cloud, const Eigen::Isometry3d& camera_pose,
                                 const Intrinsics& K, const SharedOptions& shared,
                                 const PerceptionOptions& options);

// The target's points of a cloud in the table frame (for ICP), without flying pixels when the
// cloud is organised (K.width * K.height points).
std::vector<Eigen::Vector3d> targetPoints(const CloudView& cloud,
                                          const Eigen::Isometry3d& camera_pose,
                                          const Intrinsics& K, const PerceptionOptions& options);

// The flying pixels of an organised cloud (K.width * K.height points, row-major; any other
// size: none): points at a depth edge whose depth lies off the surfaces on either side, as
// a stereo matcher mixes the two. A point is flagged when a 4-neighbour lies nearer by a
// depth step that, over the lateral spacing of one pixel at that depth (z / fx), is steeper
// than a surface seen at max_incidence_deg from its normal: tan(max_incidence_deg). A real
// surface that steep gives no return on a stereo camera, so what is left behind such a step
// is mixed depth (or the far side). The near side's border pixel of a depth edge is kept: it
// is the object's outline, which fixes an estimate's yaw; the pixels of a face seen more
// obliquely than max_incidence_deg are flagged too. max_incidence_deg <= 0: none are flagged.
std::vector<bool> flyingPixels(const CloudView& cloud, const Intrinsics& K,
                               double max_incidence_deg);

// The object frame of a pose: glyph column u along x, glyph row v (from the bottom) along
// y (flat) or z (upright), then the yaw; the origin where the glyph's cell (0, 0) corner lands.
Eigen::Isometry3d objectPose(const PlacedObject& pose, const ObjectLibrary& lib,
                             double cell_size_m);

// Points on the outer faces of the object's cubes (not the bottom on the table), table frame.
std::vector<Eigen::Vector3d> modelCloud(const std::vector<Cell3>& voxels, double cell_size_m,
                                        int samples_per_edge = 6);

// How well observed points fit a model cloud: each observed point's distance to its nearest
// model point. rms_m over all points; inlier_fraction: the share within inlier_distance_m.
// No observed point: points 0, rms_m 0, inlier_fraction 0.
struct FitQuality {
  int points = 0;
  double rms_m = 0.0;
  double inlier_fraction = 0.0;
};
FitQuality fitQuality(const std::vector<Eigen::Vector3d>& observed,
                      const std::vector<Eigen::Vector3d>& model, double inlier_distance_m);

struct IcpResult {
  Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();  // applied to the model
  bool converged = false;
  double fitness = 0.0;  // mean squared distance of matched points, m^2
  int iterations = 0;
};

// Point-to-point ICP (PCL) of the model cloud onto the observed points (table frame). The
// observed points are matched to the model (each observed point lies on some model face, while
// most model faces are never seen), and the inverse is returned as the model's correction.
// Fewer than 3 finite points on either side: returns the identity, converged = false.
// planar: the correction is a shift along the table (x, y) and a turn about the vertical,
// its z shift, roll and pitch exactly 0 (PCL's TransformationEstimation2D).
IcpResult refineByIcp(const std::vector<Eigen::Vector3d>& observed,
                      const std::vector<Eigen::Vector3d>& model, int max_iterations = 50,
                      double max_correspondence_m = 0.01, bool planar = false);

// The ICP-refined pose of a discrete estimate: the model cloud of the estimated voxels
// (options.model_samples_per_edge) onto the observed target points (table frame, thinned to
// options.downsample_leaf_m). The correction is used when ICP converged and it moves the
// object's centroid by at most options.max_correction_m and turns it by at most
// options.max_correction_deg (each widened by the basin, IcpOptions::basin_deg); else the
// discrete pose is kept.
struct RefinedPose {
  Eigen::Isometry3d discrete = Eigen::Isometry3d::Identity();  // object frame in table
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();      // refined (or discrete)
  IcpResult icp;
  double shift_m = 0.0;       // how far the correction moves the centroid
  double rotation_rad = 0.0;  // and turns the object
  bool corrected = false;     // the ICP correction was used
  FitQuality fit;             // the thinned observed points against the model at `pose`
  double start_deg = 0.0;     // the ICP start that fitted best (its turn from the estimate)
};
RefinedPose refineEstimate(const PlacedObject& estimate, const ObjectLibrary& lib,
                           double cell_size_m,
                           const std::vector<Eigen::Vector3d>& observed_target_points,
                           const IcpOptions& options);

// One point per occupied leaf cube of edge leaf_m (their mean); non-finite points dropped.
std::vector<Eigen::Vector3d> downsample(const std::vector<Eigen::Vector3d>& points, double leaf_m);

}  // namespace perception
}  // namespace ape
