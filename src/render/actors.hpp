// VTK actors shared by the 3D views (scene_view.hpp, trial_view.hpp): a
// capped tube between two points and the coloured point cloud of a frame,
// both in the camera frame (x right, y down, z forward; metres).
#pragma once

#include <limits>

#include <Eigen/Core>
#include <vtkActor.h>
#include <vtkAlgorithmOutput.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include "pipeline/pipeline.hpp"  // Frame

class vtkPolyData;

namespace pushview::render {

// An unlit-scalar actor of `port`'s output in one colour.
vtkSmartPointer<vtkActor> solid_actor(vtkAlgorithmOutput* port, const double rgb[3], double opacity = 1.0);
// The same for a poly data set built in place.
vtkSmartPointer<vtkActor> solid_actor(vtkPolyData* poly, const double rgb[3], double opacity = 1.0);

// A tube from p_cam_a to p_cam_b.
vtkSmartPointer<vtkActor> tube_actor(const Eigen::Vector3d& p_cam_a, const Eigen::Vector3d& p_cam_b, double radius_m,
                                     const double rgb[3], int sides = 12);

// The back-projected depth coloured from the BGR image (unlit: its own
// colours), every stride-th row and column so that at most about
// `max_points` points are drawn (more than output pixels add nothing), and
// only depths in (0, max_depth_m]. `centroid` (optional) gets the mean point.
vtkSmartPointer<vtkActor> cloud_actor(const Frame& f, double max_points,
                                      double max_depth_m = std::numeric_limits<double>::infinity(),
                                      Eigen::Vector3d* centroid = nullptr);

// One clipping range for a view drawn in two layers (`over` on top of
// `ren`, sharing its camera): the union of both layers' visible bounds, so
// that neither clips the other's props.
void reset_clipping_range(vtkRenderer* ren, vtkRenderer* over);

}  // namespace pushview::render
