// The 3D view of one arm trial (see trial_view.hpp).
#include "render/trial_view.hpp"

#include <algorithm>
#include <cmath>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include "render/actors.hpp"
#include "render/offscreen.hpp"

namespace pushview::render {
namespace {

template <class T>
using Ptr = vtkSmartPointer<T>;

// The arm's view shows the near scene only: the far background would set
// the camera's clipping range and shrink the arm.
constexpr double kCloudMaxDepthM = 3.0;

}  // namespace

cv::Mat render_trial_view(const TrialViewInput& in, int width, int height) {
  static const double kOrange[3] = {1.0, 0.42, 0.0}, kSteel[3] = {0.75, 0.75, 0.78}, kPath[3] = {1.0, 0.1, 0.9},
                      kBefore[3] = {0.6, 0.6, 0.6}, kAfter[3] = {0.1, 0.95, 0.2};
  ReusedWindow win(width, height);
  auto ren = Ptr<vtkRenderer>::New(), over = Ptr<vtkRenderer>::New();
  ren->SetBackground(0.10, 0.11, 0.14);
  over->SetLayer(1);
  over->SetActiveCamera(ren->GetActiveCamera());
  win->window()->SetNumberOfLayers(2);
  win->window()->AddRenderer(ren);
  win->window()->AddRenderer(over);
  if (!in.frame.bgr.empty() && in.frame.bgr.size() == in.frame.depth_m.size()) ren->AddActor(cloud_actor(in.frame, in.frame.depth_m.total() / 9.0, kCloudMaxDepthM));
  for (size_t i = 1; i < in.arm_points_cam.size(); ++i) {
    const bool rod = i + 1 == in.arm_points_cam.size();
    if ((in.arm_points_cam[i] - in.arm_points_cam[i - 1]).norm() < 1e-6) continue;
    ren->AddActor(tube_actor(in.arm_points_cam[i - 1], in.arm_points_cam[i], rod ? 0.006 : 0.055, rod ? kSteel : kOrange, 24));
  }
  for (const auto& [a, b] : in.branches_before) over->AddActor(tube_actor(a, b, 0.002, kBefore));
  for (const auto& [a, b] : in.branches_after) over->AddActor(tube_actor(a, b, 0.0025, kAfter));
  for (size_t i = 1; i < in.tool_path_cam.size(); ++i)
    if ((in.tool_path_cam[i] - in.tool_path_cam[i - 1]).norm() > 1e-6)
      over->AddActor(tube_actor(in.tool_path_cam[i - 1], in.tool_path_cam[i], 0.002, kPath, 6));
  vtkCamera* cam = ren->GetActiveCamera();
  cam->SetPosition(0, 0, 0);
  cam->SetFocalPoint(in.look_at_cam.data());
  cam->SetViewUp(0, -1, 0);
  cam->SetViewAngle(60);
  cam->OrthogonalizeViewUp();
  cam->Dolly(0.45);  // step back behind the camera so the arm's base shows
  cam->Azimuth(35);
  cam->Elevation(25);
  cam->OrthogonalizeViewUp();
  reset_clipping_range(ren, over);
  win->render();
  return win->read_bgr();
}

}  // namespace pushview::render
