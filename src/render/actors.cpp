// The shared VTK actors of the 3D views (see actors.hpp).
#include "render/actors.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <vtkCellArray.h>
#include <vtkLineSource.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>

namespace pushview::render {

template <class T>
using Ptr = vtkSmartPointer<T>;
using Eigen::Vector3d;

namespace {

Ptr<vtkActor> actor_of(vtkPolyDataMapper* mapper, const double rgb[3], double opacity) {
  mapper->ScalarVisibilityOff();
  auto actor = Ptr<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
  actor->GetProperty()->SetOpacity(opacity);
  return actor;
}

}  // namespace

Ptr<vtkActor> solid_actor(vtkAlgorithmOutput* port, const double rgb[3], double opacity) {
  auto mapper = Ptr<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(port);
  return actor_of(mapper, rgb, opacity);
}

Ptr<vtkActor> solid_actor(vtkPolyData* poly, const double rgb[3], double opacity) {
  auto mapper = Ptr<vtkPolyDataMapper>::New();
  mapper->SetInputData(poly);
  return actor_of(mapper, rgb, opacity);
}

Ptr<vtkActor> tube_actor(const Vector3d& p_cam_a, const Vector3d& p_cam_b, double radius_m, const double rgb[3],
                         int sides) {
  auto line = Ptr<vtkLineSource>::New();
  line->SetPoint1(p_cam_a.data());
  line->SetPoint2(p_cam_b.data());
  auto tubes = Ptr<vtkTubeFilter>::New();
  tubes->SetInputConnection(line->GetOutputPort());
  tubes->SetRadius(radius_m);
  tubes->SetNumberOfSides(sides);
  tubes->CappingOn();
  return solid_actor(tubes->GetOutputPort(), rgb);
}

Ptr<vtkActor> cloud_actor(const Frame& f, double max_points, double max_depth_m, Vector3d* centroid) {
  const int n_valid = cv::countNonZero(f.depth_m > 0);
  const int stride = std::max(1, int(std::ceil(std::sqrt(double(n_valid) / std::max(1000.0, max_points)))));
  auto points = Ptr<vtkPoints>::New();
  auto colours = Ptr<vtkUnsignedCharArray>::New();
  colours->SetNumberOfComponents(3);
  colours->SetName("rgb");
  Vector3d sum = Vector3d::Zero();
  for (int v = 0; v < f.depth_m.rows; v += stride) {
    const float* z = f.depth_m.ptr<float>(v);
    const cv::Vec3b* c = f.bgr.ptr<cv::Vec3b>(v);
    for (int u = 0; u < f.depth_m.cols; u += stride) {
      if (!(z[u] > 0) || !std::isfinite(z[u]) || z[u] > max_depth_m) continue;
      const Vector3d p = backproject(f.K, u, v, z[u]);
      points->InsertNextPoint(p.data());
      const unsigned char rgb[3] = {c[u][2], c[u][1], c[u][0]};
      colours->InsertNextTypedTuple(rgb);
      sum += p;
    }
  }
  const vtkIdType n = points->GetNumberOfPoints();
  if (centroid) *centroid = n ? Vector3d(sum / double(n)) : Vector3d(0, 0, 1);
  auto verts = Ptr<vtkCellArray>::New();
  verts->InsertNextCell(n);
  for (vtkIdType i = 0; i < n; ++i) verts->InsertCellPoint(i);
  auto poly = Ptr<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetVerts(verts);
  poly->GetPointData()->SetScalars(colours);
  auto mapper = Ptr<vtkPolyDataMapper>::New();
  mapper->SetInputData(poly);
  mapper->SetColorModeToDirectScalars();
  auto actor = Ptr<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetPointSize(2);
  actor->GetProperty()->LightingOff();
  return actor;
}

void reset_clipping_range(vtkRenderer* ren, vtkRenderer* over) {
  double b0[6], b1[6];
  ren->ComputeVisiblePropBounds(b0);
  over->ComputeVisiblePropBounds(b1);
  if (b1[0] <= b1[1])  // the overlay has visible props
    for (int i = 0; i < 3; ++i) b0[2 * i] = std::min(b0[2 * i], b1[2 * i]), b0[2 * i + 1] = std::max(b0[2 * i + 1], b1[2 * i + 1]);
  ren->ResetCameraClippingRange(b0);
}

}  // namespace pushview::render
