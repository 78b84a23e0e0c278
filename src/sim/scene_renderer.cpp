// SceneRenderer (see scene_renderer.hpp). The colour pass uses two layers:
// layer 0 the far background (sky, ground, next-row canopies), layer 1 the
// tree with the sun's shadow map, so that the shadow map only spans the tree
// (about 1 m) and stays sharp. The ID pass draws everything in one layer.
// Camera: the OpenCV pinhole of the contract (x right, y down, z forward),
// principal point through vtkCamera::SetWindowCenter, fy sets the view angle
// and fx the explicit aspect ratio.
#include "sim/scene_renderer.hpp"

#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCameraPass.h>
#include <vtkLight.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderPassCollection.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkSequencePass.h>
#include <vtkShadowMapBakerPass.h>
#include <vtkShadowMapPass.h>
#include <vtkSmartPointer.h>
#include <vtkTexture.h>

#include "render/offscreen.hpp"
#include "sim/lighting.hpp"
#include "sim/mesh_builder.hpp"
#include "sim/textures.hpp"

namespace pushview::sim {
namespace {
using V = Eigen::Vector3d;
constexpr double kNear = 0.05;

template <class T>
using Ptr = vtkSmartPointer<T>;

void setup_camera(vtkCamera* cam, const Intrinsics& K, double far) {
  cam->SetPosition(0, 0, 0);
  cam->SetFocalPoint(0, 0, 1);
  cam->SetViewUp(0, -1, 0);
  cam->SetViewAngle(2.0 * std::atan(0.5 * K.height / K.fy) * 180.0 / 3.14159265358979323846);
  // The optical axis lands on pixel (cx, cy): see vtkCamera::ComputeProjectionTransform.
  cam->SetWindowCenter(1.0 - 2.0 * (K.cx + 0.5) / K.width, 2.0 * (K.cy + 0.5) / K.height - 1.0);
  // Non-square pixels (fx != fy): the horizontal extent follows fx.
  cam->SetUseExplicitAspectRatio(true);
  cam->SetExplicitAspectRatio((K.width * K.fy) / (K.height * K.fx));
  cam->SetClippingRange(kNear, far);
}

Ptr<vtkActor> actor(vtkPolyData* pd, bool ids) {
  auto mapper = Ptr<vtkPolyDataMapper>::New();
  mapper->SetInputData(pd);
  mapper->SetColorModeToDirectScalars();
  mapper->ScalarVisibilityOn();
  auto a = Ptr<vtkActor>::New();
  a->SetMapper(mapper);
  if (ids) {
    mapper->SetScalarModeToUseCellData();
    a->GetProperty()->LightingOff();
    a->GetProperty()->SetAmbient(0.0);
    a->GetProperty()->SetDiffuse(1.0);
    a->GetProperty()->SetSpecular(0.0);
    a->GetProperty()->SetInterpolationToFlat();
  } else {
    mapper->SetScalarModeToUsePointData();
  }
  return a;
}

void material(vtkActor* a, double ambient, double diffuse, double specular, double power) {
  a->GetProperty()->SetAmbient(ambient);
  a->GetProperty()->SetDiffuse(diffuse);
  a->GetProperty()->SetSpecular(specular);
  a->GetProperty()->SetSpecularPower(power);
  a->GetProperty()->SetSpecularColor(1, 1, 1);
}

void add_lights(vtkRenderer* ren, const LightingPreset& L, const V& sun_dir, const V& focus) {
  ren->AutomaticLightCreationOff();
  ren->RemoveAllLights();
  if (L.sun_intensity > 0) {
    auto sun = Ptr<vtkLight>::New();
    sun->SetLightTypeToSceneLight();
    sun->PositionalOff();
    const V pos = focus - sun_dir.normalized() * 3.0;
    sun->SetPosition(pos.x(), pos.y(), pos.z());
    sun->SetFocalPoint(focus.x(), focus.y(), focus.z());
    sun->SetColor(L.sun_rgb.x(), L.sun_rgb.y(), L.sun_rgb.z());
    sun->SetIntensity(L.sun_intensity);
    ren->AddLight(sun);
  }
  auto fill = Ptr<vtkLight>::New();  // headlights never cast shadows (vtkShadowMapBakerPass)
  fill->SetLightTypeToHeadlight();
  fill->SetColor(L.fill_rgb.x(), L.fill_rgb.y(), L.fill_rgb.z());
  fill->SetIntensity(L.fill_intensity);
  ren->AddLight(fill);
}

}  // namespace

struct SceneRenderer::Impl {
  render::OffscreenWindow win;
  Impl(int w, int h) : win(w, h) {}

  void clear() {
    vtkRenderWindow* rw = win.window();
    auto* rens = rw->GetRenderers();
    std::vector<vtkRenderer*> all;
    rens->InitTraversal();
    while (vtkRenderer* r = rens->GetNextItem()) all.push_back(r);
    for (vtkRenderer* r : all) {
      r->ReleaseGraphicsResources(rw);
      rw->RemoveRenderer(r);
    }
  }
};

SceneRenderer::SceneRenderer(int width, int height) : impl_(std::make_unique<Impl>(width, height)) {}
SceneRenderer::~SceneRenderer() = default;

cv::Mat SceneRenderer::color(const SceneModel& m) { return color(m, lighting_preset(m.lighting)); }

cv::Mat SceneRenderer::color(const SceneModel& m, const LightingPreset& L) {
  const V sun_dir = m.sun_dir.norm() > 1e-9 ? V(m.sun_dir) : L.sun_dir;
  const int ti = m.target_index();
  const V focus = ti >= 0 ? m.fruits[ti].center : V(0, 0, 0.6);
  vtkRenderWindow* rw = impl_->win.window();
  impl_->clear();
  rw->SetNumberOfLayers(2);
  auto back = Ptr<vtkRenderer>::New(), tree = Ptr<vtkRenderer>::New();
  back->SetLayer(0);
  tree->SetLayer(1);
  back->SetBackground(L.sky_horizon.x(), L.sky_horizon.y(), L.sky_horizon.z());
  setup_camera(back->GetActiveCamera(), m.camera, m.background.sky_z * 1.5);
  tree->SetActiveCamera(back->GetActiveCamera());
  add_lights(back, L, sun_dir, focus);
  add_lights(tree, L, sun_dir, focus);

  // Background layer.
  auto sky = actor(sky_mesh(m, L, sun_dir, false), false);
  sky->GetProperty()->LightingOff();
  material(sky, 0.0, 1.0, 0.0, 1.0);
  back->AddActor(sky);
  auto ground = actor(ground_mesh(m, false), false);
  material(ground, L.ambient + 0.1, 0.8, 0.0, 1.0);
  ground->SetTexture(make_texture(ground_texture(m.background.ground_rgb, m.background.tex_seed)));
  back->AddActor(ground);
  auto blobs = actor(blob_mesh(m, L, false), false);
  material(blobs, L.ambient + 0.25, 0.7, 0.0, 1.0);
  blobs->SetTexture(make_texture(foliage_texture(m.background.tex_seed + 1)));
  back->AddActor(blobs);

  // Tree layer.
  const bool citrus = m.fruit_type != "apple";
  auto branches = actor(branch_mesh(m, false), false);
  material(branches, L.ambient, 0.9, 0.04, 8.0);
  branches->SetTexture(make_texture(bark_texture(m.bark_seed)));
  tree->AddActor(branches);
  auto leaves = actor(leaf_mesh(m, false), false);
  material(leaves, L.ambient + L.leaf_translucency, 0.85, citrus ? 0.22 : 0.1, citrus ? 24.0 : 12.0);
  tree->AddActor(leaves);
  auto stems = actor(stem_mesh(m, false), false);
  material(stems, L.ambient, 0.9, 0.0, 1.0);
  tree->AddActor(stems);
  for (size_t i = 0; i < m.fruits.size(); ++i) {
    const Fruit& f = m.fruits[i];
    auto a = actor(fruit_mesh(f, int(i) + 1, false), false);
    const double spec = f.type == "apple" ? 0.3 : f.type == "lemon" ? 0.28 : 0.22;
    material(a, L.ambient, 0.9, spec, f.type == "apple" ? 30.0 : 18.0);
    a->SetTexture(make_texture(fruit_texture(f.type, f.rgb, f.rgb2, f.tex_seed)));
    tree->AddActor(a);
  }
  for (size_t k = 0; k < m.decoys.size(); ++k) {  // glossy, untextured balls
    auto a = actor(decoy_mesh(m, int(k), false), false);
    material(a, L.ambient, 0.85, m.decoys[k].shine, 60.0);
    tree->AddActor(a);
  }
  Ptr<vtkCameraPass> cam_pass;
  if (L.shadows && L.sun_intensity > 0) {
    auto shadows = Ptr<vtkShadowMapPass>::New();
    shadows->GetShadowMapBakerPass()->SetResolution(2048);
    auto passes = Ptr<vtkRenderPassCollection>::New();
    passes->AddItem(shadows->GetShadowMapBakerPass());
    passes->AddItem(shadows);
    auto seq = Ptr<vtkSequencePass>::New();
    seq->SetPasses(passes);
    cam_pass = Ptr<vtkCameraPass>::New();
    cam_pass->SetDelegatePass(seq);
    tree->SetPass(cam_pass);
  }
  rw->AddRenderer(back);
  rw->AddRenderer(tree);
  impl_->win.render();
  cv::Mat bgr = impl_->win.read_bgr();
  if (cam_pass) cam_pass->ReleaseGraphicsResources(rw);
  impl_->clear();
  rw->SetNumberOfLayers(1);
  return bgr;
}

IdRender SceneRenderer::ids(const SceneModel& m, int fruit_only) {
  vtkRenderWindow* rw = impl_->win.window();
  impl_->clear();
  rw->SetNumberOfLayers(1);
  auto ren = Ptr<vtkRenderer>::New();
  ren->SetBackground(0, 0, 0);
  const double far = m.background.sky_z * 1.5;
  setup_camera(ren->GetActiveCamera(), m.camera, far);
  if (fruit_only >= 0) {
    ren->AddActor(actor(fruit_mesh(m.fruits.at(fruit_only), fruit_only + 1, true), true));
  } else {
    const LightingPreset L = lighting_preset(m.lighting);
    const V sun_dir = m.sun_dir.norm() > 1e-9 ? V(m.sun_dir) : L.sun_dir;
    ren->AddActor(actor(sky_mesh(m, L, sun_dir, true), true));
    ren->AddActor(actor(ground_mesh(m, true), true));
    ren->AddActor(actor(blob_mesh(m, L, true), true));
    ren->AddActor(actor(branch_mesh(m, true), true));
    ren->AddActor(actor(leaf_mesh(m, true), true));
    ren->AddActor(actor(stem_mesh(m, true), true));
    for (size_t i = 0; i < m.fruits.size(); ++i)
      ren->AddActor(actor(fruit_mesh(m.fruits[i], m.fruits[i].id, true), true));
    for (size_t k = 0; k < m.decoys.size(); ++k) ren->AddActor(actor(decoy_mesh(m, int(k), true), true));
  }
  rw->AddRenderer(ren);
  impl_->win.render();
  double near_far[2];
  ren->GetActiveCamera()->GetClippingRange(near_far);
  const cv::Mat bgr = impl_->win.read_bgr();
  const cv::Mat zb = impl_->win.read_zbuffer();
  impl_->clear();
  IdRender out;
  out.cat.create(bgr.size(), CV_8UC1);
  out.idx.create(bgr.size(), CV_16UC1);
  out.z_m.create(bgr.size(), CV_32FC1);
  const double n = near_far[0], f = near_far[1];
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* c = bgr.ptr<cv::Vec3b>(y);
    const float* d = zb.ptr<float>(y);
    uint8_t* cat = out.cat.ptr<uint8_t>(y);
    uint16_t* idx = out.idx.ptr<uint16_t>(y);
    float* z = out.z_m.ptr<float>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      cat[x] = c[x][2];  // BGR: R is the category
      idx[x] = uint16_t((c[x][1] << 8) | c[x][0]);
      // window depth -> eye z of a perspective projection with range [n, f]
      z[x] = d[x] >= 1.0f || cat[x] == kNone ? 0.0f : float(n * f / (f - double(d[x]) * (f - n)));
    }
  }
  return out;
}

SceneRenderer& thread_renderer(int width, int height) {
  thread_local std::map<std::pair<int, int>, std::unique_ptr<SceneRenderer>> cache;
  auto& r = cache[{width, height}];
  if (!r) r = std::make_unique<SceneRenderer>(width, height);
  return *r;
}

}  // namespace pushview::sim
