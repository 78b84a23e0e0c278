// Tests of render/offscreen: an OSMesa-backed VTK window renders with no DISPLAY.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>

#include "render/offscreen.hpp"

using pushview::render::OffscreenWindow;

namespace {
// A red unlit sphere of radius 1 at the origin on a blue background, seen from z = 5.
void add_sphere_scene(OffscreenWindow& ow) {
  auto sphere = vtkSmartPointer<vtkSphereSource>::New();
  sphere->SetRadius(1.0);
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(48);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(sphere->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(1.0, 0.0, 0.0);
  actor->GetProperty()->LightingOff();  // flat colour: exact pixel values
  auto ren = vtkSmartPointer<vtkRenderer>::New();
  ren->AddActor(actor);
  ren->SetBackground(0.0, 0.0, 1.0);
  ren->GetActiveCamera()->SetPosition(0, 0, 5);
  ren->GetActiveCamera()->SetFocalPoint(0, 0, 0);
  ren->GetActiveCamera()->SetViewUp(0, 1, 0);
  ren->ResetCameraClippingRange();
  ow.window()->AddRenderer(ren);
}
}  // namespace

TEST_CASE("offscreen window renders a sphere without DISPLAY") {
  unsetenv("DISPLAY");
  OffscreenWindow ow(160, 120);
  REQUIRE(ow.width() == 160);
  REQUIRE(ow.height() == 120);
  add_sphere_scene(ow);
  ow.render();
  cv::Mat bgr = ow.read_bgr();
  REQUIRE(bgr.type() == CV_8UC3);
  REQUIRE(bgr.rows == 120);
  REQUIRE(bgr.cols == 160);
  cv::Vec3b centre = bgr.at<cv::Vec3b>(60, 80), corner = bgr.at<cv::Vec3b>(2, 2);
  CHECK(centre == cv::Vec3b(0, 0, 255));  // red sphere (BGR)
  CHECK(corner == cv::Vec3b(255, 0, 0));  // blue background

  cv::Mat z = ow.read_zbuffer();
  REQUIRE(z.type() == CV_32FC1);
  float zc = z.at<float>(60, 80), zcorner = z.at<float>(2, 2);
  CHECK(zcorner == Approx(1.0f));
  CHECK(zc > 0.0f);
  CHECK(zc < 1.0f);
  // The sphere bulges towards the camera: its rim is farther than its centre.
  float zrim = z.at<float>(60, 80 + 20);
  CHECK(bgr.at<cv::Vec3b>(60, 100) == cv::Vec3b(0, 0, 255));
  CHECK(zrim > zc);
}

TEST_CASE("offscreen image rows start at the top") {
  unsetenv("DISPLAY");
  OffscreenWindow ow(100, 100);
  add_sphere_scene(ow);
  // Look from slightly below: the sphere appears in the upper half of the image.
  auto* ren = ow.window()->GetRenderers()->GetFirstRenderer();
  ren->GetActiveCamera()->SetFocalPoint(0, -1.2, 0);
  ren->GetActiveCamera()->SetPosition(0, -1.2, 5);
  ren->ResetCameraClippingRange();
  ow.render();
  cv::Mat bgr = ow.read_bgr();
  CHECK(bgr.at<cv::Vec3b>(25, 50) == cv::Vec3b(0, 0, 255));
  CHECK(bgr.at<cv::Vec3b>(85, 50) == cv::Vec3b(255, 0, 0));
}

TEST_CASE("two offscreen windows on one thread, and windows on other threads") {
  unsetenv("DISPLAY");
  OffscreenWindow a(64, 48), b(80, 60);
  add_sphere_scene(a);
  add_sphere_scene(b);
  a.render();
  b.render();
  a.render();
  CHECK(a.read_bgr().at<cv::Vec3b>(24, 32) == cv::Vec3b(0, 0, 255));
  CHECK(b.read_bgr().at<cv::Vec3b>(30, 40) == cv::Vec3b(0, 0, 255));

  bool ok[2] = {false, false};
  std::thread t[2];
  for (int i = 0; i < 2; ++i)
    t[i] = std::thread([&ok, i] {
      OffscreenWindow w(64, 48);
      add_sphere_scene(w);
      for (int k = 0; k < 3; ++k) w.render();
      ok[i] = w.read_bgr().at<cv::Vec3b>(24, 32) == cv::Vec3b(0, 0, 255);
    });
  for (auto& th : t) th.join();
  CHECK(ok[0]);
  CHECK(ok[1]);
}

TEST_CASE("encode_png round-trips") {
  cv::Mat img(10, 12, CV_8UC3, cv::Scalar(10, 20, 30));
  std::string png = pushview::render::encode_png(img);
  REQUIRE(png.size() > 8);
  CHECK(png.substr(1, 3) == "PNG");
  std::vector<unsigned char> bytes(png.begin(), png.end());
  cv::Mat back = cv::imdecode(bytes, cv::IMREAD_COLOR);
  REQUIRE(back.size() == img.size());
  CHECK(cv::norm(back, img, cv::NORM_INF) == 0);
  CHECK_THROWS(pushview::render::encode_png(cv::Mat()));
}

TEST_CASE("ReusedWindow hands back a cleared window of the same size") {
  unsetenv("DISPLAY");
  OffscreenWindow* first = nullptr;
  {
    pushview::render::ReusedWindow w(72, 40);
    first = &*w;
    add_sphere_scene(*w);
    w->window()->SetNumberOfLayers(2);
    w->render();
    CHECK(w->read_bgr().at<cv::Vec3b>(20, 36) == cv::Vec3b(0, 0, 255));
    pushview::render::ReusedWindow nested(72, 40);  // in use: a second window
    CHECK(&*nested != first);
  }
  pushview::render::ReusedWindow again(72, 40);
  CHECK(&*again == first);
  CHECK(again->window()->GetRenderers()->GetNumberOfItems() == 0);
  CHECK(again->window()->GetNumberOfLayers() == 1);
  add_sphere_scene(*again);
  again->render();
  CHECK(again->read_bgr().at<cv::Vec3b>(20, 36) == cv::Vec3b(0, 0, 255));
}
