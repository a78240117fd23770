#pragma once
// The scene model: seabed, water, materials and assets as the user described them. Immutable
// after loading; the renderer and the filter take it by const reference.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "flsim/geometry/pose.h"

namespace flsim {

/// Acoustic surface properties of a material.
struct Material {
  double reflectivity{0.5};  // [-] backscatter strength at normal incidence, in (0, 1]
  double specular{0.0};      // [-] share of the echo in the specular lobe, in [0, 1]
  double roughness{0.3};     // [-] RMS surface slope; widens the specular lobe, > 0

  /// Throws Error naming `where` and the field when a value is out of range.
  void validate(const std::string& where) const;
};

/// The seabed: a plane at z = -depth_m, optionally raised by a heightmap, with procedural
/// micro-relief (RMS slope `roughness`, optional sand ripples) that gives sonar images their
/// seabed texture.
struct SeabedSpec {
  double depth_m{30.0};                  // [m] seabed below the map origin (z = -depth_m)
  double reflectivity{0.3};              // [-] Lambertian backscatter strength
  double roughness{0.12};                // [-] RMS slope of the micro-relief (0 = mirror-flat)
  double ripple_wavelength_m{0.0};       // [m] sand ripple wavelength, 0 = no ripples
  double ripple_direction_rad{0.0};      // [rad] direction of the ripple crests' normal in M
  double ripple_slope{0.15};             // [-] peak slope of the ripples
  std::string heightmap;                 // image file (8/16-bit grey), empty = flat
  double heightmap_resolution_m{1.0};    // [m] ground size of one heightmap pixel
  double heightmap_height_m{1.0};        // [m] height of a white pixel above the plane
  Vector2 heightmap_origin_m{0.0, 0.0};  // [m] map x, y of the heightmap's centre
  uint64_t texture_seed{1};              // micro-relief seed (the scene, not the run)
};

/// Sea water. Absorption is given directly or derived from frequency, temperature, salinity
/// and pH (Ainslie & McColm 1998).
struct WaterSpec {
  double sound_speed_mps{1500.0};             // [m/s]
  std::optional<double> absorption_db_per_m;  // [dB/m] one way; unset = derived
  double temperature_c{10.0};                 // [deg C]
  double salinity_ppt{35.0};                  // [ppt]
  double ph{8.0};                             // [-]

  /// One-way absorption [dB/m] at `frequency_hz` and `depth_m`.
  double absorptionDbPerM(double frequency_hz, double depth_m) const;
};

/// One asset of the plant.
struct AssetSpec {
  std::string name;                    // unique within the scene
  std::string class_name;              // detector class (assets may share one)
  std::string mesh_path;               // resolved against the scene file's folder
  std::string up_axis{"z"};            // "z" or "y": the mesh file's up axis
  Pose3 pose;                          // X_MA: asset frame in the map frame
  double scale{1.0};                   // [-] uniform mesh scale
  std::string material;                // key into SceneDescription::materials
  std::optional<Vector2> footprint_m;  // [m] x-y extent in the asset frame; unset = from mesh
};

struct SceneDescription {
  std::string source;  // the file it came from (for messages)
  SeabedSpec seabed;
  WaterSpec water;
  std::map<std::string, Material> materials;
  std::vector<AssetSpec> assets;
};

}  // namespace flsim
