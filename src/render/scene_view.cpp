// render_scene_view (scene_view.hpp): builds VTK actors for the cloud, the
// frustum, the lines, the push and the ground truth, in the camera frame
// (x right, y down, z forward; metres), and renders them through OffscreenWindow.
#include "render/scene_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkConeSource.h>
#include <vtkLineSource.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>

#include "render/actors.hpp"
#include "render/offscreen.hpp"

namespace pushview::render {
namespace {

template <class T>
using Ptr = vtkSmartPointer<T>;
using Eigen::Vector3d;

const double kYellow[3] = {1.0, 0.85, 0.0}, kBlue[3] = {0.15, 0.45, 1.0}, kGreen[3] = {0.0, 0.9, 0.1},
             kRed[3] = {1.0, 0.0, 0.0}, kGrey[3] = {0.88, 0.88, 0.88}, kFrustum[3] = {0.3, 0.9, 1.0};

// The elliptical cone of result.hpp ViewFrustum: apex at the origin, base
// ellipse (a along x_axis, b along y_axis) around center_m.
Ptr<vtkActor> frustum_actor(const FruitEstimate& fruit) {
  ViewFrustum fr = fruit.frustum;
  const Vector3d axis = fr.center_m.normalized();
  if (fr.a_m <= 0 || fr.b_m <= 0) {  // not filled in: the fruit's own size
    fr.a_m = 0.5 * fruit.size_m.x();
    fr.b_m = 0.5 * fruit.size_m.y();
  }
  // Axes orthogonal to the cone axis (fall back to the image axes).
  Vector3d x = fr.x_axis - fr.x_axis.dot(axis) * axis;
  if (x.norm() < 1e-6) x = Vector3d::UnitX() - axis.x() * axis;
  x.normalize();
  const Vector3d y = axis.cross(x).normalized() * (axis.cross(x).dot(fr.y_axis) < 0 ? -1.0 : 1.0);
  const int k = 64;
  auto points = Ptr<vtkPoints>::New();
  points->InsertNextPoint(0, 0, 0);
  for (int i = 0; i < k; ++i) {
    const double t = 2 * M_PI * i / k;
    const Vector3d p = fr.center_m + fr.a_m * std::cos(t) * x + fr.b_m * std::sin(t) * y;
    points->InsertNextPoint(p.data());
  }
  auto tris = Ptr<vtkCellArray>::New();
  for (int i = 0; i < k; ++i) {
    const vtkIdType tri[3] = {0, 1 + i, 1 + (i + 1) % k};
    tris->InsertNextCell(3, tri);
  }
  auto poly = Ptr<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(tris);
  auto actor = solid_actor(poly, kFrustum, 0.22);
  actor->GetProperty()->LightingOff();
  actor->GetProperty()->BackfaceCullingOff();
  return actor;
}

// A wire pyramid for the RGB-D camera: apex at the origin, the image corners at z = 4 cm.
Ptr<vtkActor> camera_glyph(const Intrinsics& K) {
  const double z = 0.04;
  const Vector3d c[4] = {backproject(K, -0.5, -0.5, z), backproject(K, K.width - 0.5, -0.5, z),
                         backproject(K, K.width - 0.5, K.height - 0.5, z),
                         backproject(K, -0.5, K.height - 0.5, z)};
  auto points = Ptr<vtkPoints>::New();
  points->InsertNextPoint(0, 0, 0);
  for (const auto& p : c) points->InsertNextPoint(p.data());
  auto lines = Ptr<vtkCellArray>::New();
  for (vtkIdType i = 1; i <= 4; ++i) {
    const vtkIdType spoke[2] = {0, i}, edge[2] = {i, i % 4 + 1};
    lines->InsertNextCell(2, spoke);
    lines->InsertNextCell(2, edge);
  }
  auto poly = Ptr<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetLines(lines);
  const double white[3] = {1, 1, 1};
  auto actor = solid_actor(poly, white);
  actor->GetProperty()->SetLineWidth(2);
  actor->GetProperty()->LightingOff();
  return actor;
}

void add_push(vtkRenderer* ren, const PushAction& push) {
  auto sphere = Ptr<vtkSphereSource>::New();
  sphere->SetCenter(push.point_m.data());
  sphere->SetRadius(0.009);
  sphere->SetThetaResolution(24);
  sphere->SetPhiResolution(16);
  ren->AddActor(solid_actor(sphere->GetOutputPort(), kRed));
  const double len = push.distance_m;
  if (!(len > 0) || push.direction.norm() < 1e-9) return;
  const Vector3d d = push.direction.normalized();
  const double head = std::min(0.4 * len, 0.025);
  const Vector3d tip = push.point_m + len * d, base = tip - head * d;
  ren->AddActor(tube_actor(push.point_m, base, 0.003, kRed));
  auto cone = Ptr<vtkConeSource>::New();
  const Vector3d mid = 0.5 * (tip + base);
  cone->SetCenter(mid.data());
  cone->SetDirection(d.data());
  cone->SetHeight(head);
  cone->SetRadius(0.008);
  cone->SetResolution(24);
  ren->AddActor(solid_actor(cone->GetOutputPort(), kRed));
}

}  // namespace

cv::Mat render_scene_view(const Frame& frame, const PipelineResult& result,
                          const std::vector<SceneBranch>& gt_branches, double azimuth_deg,
                          double elevation_deg, int width, int height) {
  if (frame.bgr.empty() || frame.depth_m.empty() || frame.bgr.size() != frame.depth_m.size() ||
      frame.bgr.type() != CV_8UC3 || frame.depth_m.type() != CV_32FC1 || !frame.K.valid())
    throw std::invalid_argument("render_scene_view: the frame needs BGR and depth of one size and a valid camera");
  ReusedWindow win(width, height);
  // Layer 0: the cloud, the camera glyph and the translucent frustum. Layer 1
  // (depth cleared, same camera): lines, push and ground-truth axes, drawn over
  // the cloud, since detected lines lie on the branch axes, inside the bark.
  auto ren = Ptr<vtkRenderer>::New(), over = Ptr<vtkRenderer>::New();
  ren->SetBackground(0.10, 0.11, 0.14);
  over->SetLayer(1);
  over->SetActiveCamera(ren->GetActiveCamera());
  win->window()->SetNumberOfLayers(2);
  win->window()->AddRenderer(ren);
  win->window()->AddRenderer(over);

  Vector3d centroid;
  ren->AddActor(cloud_actor(frame, double(width) * height, std::numeric_limits<double>::infinity(), &centroid));
  ren->AddActor(camera_glyph(frame.K));
  for (const auto& b : gt_branches) over->AddActor(tube_actor(b.p0_m, b.p1_m, 0.0015, kGrey));
  const int chosen = result.push ? result.push->line_index : -1;
  for (size_t i = 0; i < result.lines.size(); ++i) {
    const auto& l = result.lines[i];
    const double* c = int(i) == chosen ? kGreen : l.near_view ? kBlue : kYellow;
    over->AddActor(tube_actor(l.p0_m, l.p1_m, int(i) == chosen ? 0.0045 : 0.0035, c));
  }
  if (result.push) add_push(over, *result.push);
  const bool has_fruit = result.fruit && result.fruit->center_m.z() > 0;
  if (has_fruit) ren->AddActor(frustum_actor(*result.fruit));

  // The RGB-D camera's own view (y down: view up is -y), turned about the target.
  const Vector3d target = has_fruit ? result.fruit->center_m : centroid;
  vtkCamera* cam = ren->GetActiveCamera();
  cam->SetPosition(0, 0, 0);
  cam->SetFocalPoint(target.data());
  cam->SetViewUp(0, -1, 0);
  cam->SetViewAngle(2.0 * std::atan(0.5 * frame.K.height / frame.K.fy) * 180.0 / M_PI * 1.1);
  cam->OrthogonalizeViewUp();
  cam->Azimuth(azimuth_deg);
  cam->Elevation(elevation_deg);
  cam->OrthogonalizeViewUp();
  reset_clipping_range(ren, over);
  win->render();
  return win->read_bgr();
}

}  // namespace pushview::render
