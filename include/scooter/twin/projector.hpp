#pragma once
// The twin's projector (DESIGN §2 "Projector"): the MuJoCo camera "projector" of the robot's MJCF
// at the EPSON's 1920 x 1080, and the paper's calibration measurement simulated on a wall.

#include "scooter/twin/renderer.hpp"
#include "scooter/twin/world.hpp"
#include "scooter/wire/camera_model.hpp"
#include "scooter/wire/wall_measurement.hpp"

namespace scooter::twin {

constexpr int kProjectorWidth_px = 1920;
constexpr int kProjectorHeight_px = 1080;

/// The projector's true geometry: intrinsics (from the camera's fovy, square pixels, centred
/// principal point) and its optical frame in the vehicle frame, now.
wire::CameraModel projectorModel(const World& world);

/// The paper's measurement (§5.1): the projector shows a full-frame test image on a wall
/// `distance_m` in front of it, square to its axis; the image's corners and the axis' foot are
/// traced through its lens (rays from its centre through the frustum's edges, as MuJoCo draws
/// them: vertical field of view fovy, aspect w/h) onto the wall, and measured there as a person
/// with a tape would: W, H, and the principal point's X, Y from the left and top edges.
wire::WallMeasurement measureOnWall(const World& world, double distance_m);

/// What the user sees: a free camera's view with the projector's light added where the
/// projector's image is white and the surface there is in the projector's view (not in the
/// shadow of something nearer to it).
struct LitScene {
  wire::RgbImage rgb;
  wire::Image<std::uint8_t> lit;  // 1 where the projector's light falls
  RenderedView view;              // the view without the light (rgb, depth, camera)
};
LitScene renderLitScene(Renderer& renderer, const World& world, const FreeCamera& camera,
                        const wire::ProjectorImage& image, int width_px, int height_px);

}  // namespace scooter::twin
