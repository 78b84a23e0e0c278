// scatter_plot and bar_chart (charts.hpp): a vtkChartXY in a vtkContextActor
// inside a renderer of an OffscreenWindow (no vtkContextView, which would open
// its own on-screen window).
#include "render/charts.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkPen.h>
#include <vtkPlotBar.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include "render/offscreen.hpp"

namespace pushview::render {
namespace {

template <class T>
using Ptr = vtkSmartPointer<T>;

// Tableau 10: distinct and readable on white.
const unsigned char kPalette[][3] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},
                                     {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127},
                                     {188, 189, 34},  {23, 190, 207}};
const unsigned char* colour(size_t i) { return kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))]; }

void style_text(vtkTextProperty* p, int size, bool bold) {
  p->SetFontFamilyToArial();
  p->SetFontSize(size);
  p->SetBold(bold);
  p->SetColor(0.1, 0.1, 0.1);
}

Ptr<vtkChartXY> make_chart(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                           bool legend) {
  auto chart = Ptr<vtkChartXY>::New();
  chart->SetTitle(title);
  style_text(chart->GetTitleProperties(), 18, true);
  for (int a : {vtkAxis::BOTTOM, vtkAxis::LEFT}) {
    vtkAxis* axis = chart->GetAxis(a);
    axis->SetTitle(a == vtkAxis::BOTTOM ? xlabel : ylabel);
    style_text(axis->GetTitleProperties(), 15, true);
    style_text(axis->GetLabelProperties(), 13, false);
    axis->GetGridPen()->SetColor(220, 220, 220, 255);
    axis->GetPen()->SetColor(60, 60, 60, 255);
  }
  chart->SetShowLegend(legend);
  if (legend) {
    vtkChartLegend* l = chart->GetLegend();
    style_text(l->GetLabelProperties(), 13, false);
    l->GetBrush()->SetColor(255, 255, 255, 230);
    l->GetPen()->SetColor(160, 160, 160, 255);
    l->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    l->SetVerticalAlignment(vtkChartLegend::TOP);
  }
  return chart;
}

// Draws the chart on a white background and reads the image back.
cv::Mat draw(vtkChartXY* chart, int width, int height) {
  ReusedWindow win(width, height);
  auto actor = Ptr<vtkContextActor>::New();
  actor->GetScene()->AddItem(chart);
  auto ren = Ptr<vtkRenderer>::New();
  ren->SetBackground(1.0, 1.0, 1.0);
  ren->AddActor(actor);
  win->window()->AddRenderer(ren);
  win->render();
  return win->read_bgr();
}

// Extra room above the data, as a fraction of the data range, so that the
// legend (top right, ~20 px per entry) does not cover the highest values.
double legend_room(size_t entries, int height) {
  if (entries == 0) return 0.06;
  const double legend_px = 20.0 * double(entries) + 14.0, plot_px = std::max(60.0, height - 90.0);
  return std::min(1.5, legend_px / std::max(30.0, plot_px - legend_px)) + 0.04;
}

Ptr<vtkDoubleArray> column(const char* name, const std::vector<double>& v) {
  auto a = Ptr<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfValues(vtkIdType(v.size()));
  for (size_t i = 0; i < v.size(); ++i) a->SetValue(vtkIdType(i), v[i]);
  return a;
}

}  // namespace

cv::Mat scatter_plot(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                     const std::vector<Series>& series, int width, int height) {
  auto chart = make_chart(title, xlabel, ylabel, !series.empty());
  for (size_t i = 0; i < series.size(); ++i) {
    const Series& s = series[i];
    if (s.x.size() != s.y.size())
      throw std::invalid_argument("scatter_plot: series \"" + s.name + "\" has " + std::to_string(s.x.size()) +
                                  " x but " + std::to_string(s.y.size()) + " y values");
    auto table = Ptr<vtkTable>::New();
    table->AddColumn(column("x", s.x));
    table->AddColumn(column(s.name.empty() ? "series" : s.name.c_str(), s.y));
    auto* plot = vtkPlotPoints::SafeDownCast(chart->AddPlot(vtkChart::POINTS));
    plot->SetInputData(table, 0, 1);
    const unsigned char* c = colour(i);
    plot->SetColor(c[0], c[1], c[2], 220);
    plot->SetMarkerStyle(vtkPlotPoints::CIRCLE);
    plot->SetMarkerSize(10);
    plot->SetLabel(s.name);
  }
  // Fixed ranges with a margin, so that markers on the data bounds are whole.
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (const auto& s : series)
    for (size_t k = 0; k < s.x.size(); ++k)
      if (std::isfinite(s.x[k]) && std::isfinite(s.y[k])) {
        lo[0] = std::min(lo[0], s.x[k]), hi[0] = std::max(hi[0], s.x[k]);
        lo[1] = std::min(lo[1], s.y[k]), hi[1] = std::max(hi[1], s.y[k]);
      }
  const int axes[2] = {vtkAxis::BOTTOM, vtkAxis::LEFT};
  for (int a = 0; a < 2; ++a) {
    if (!(lo[a] <= hi[a])) lo[a] = 0, hi[a] = 1;  // no data
    const double range = hi[a] > lo[a] ? hi[a] - lo[a] : 1.0;
    const double top = a == 1 ? legend_room(series.size(), height) : 0.06;
    chart->GetAxis(axes[a])->SetBehavior(vtkAxis::FIXED);
    chart->GetAxis(axes[a])->SetRange(lo[a] - 0.06 * range, hi[a] + top * range);
  }
  return draw(chart, width, height);
}

cv::Mat bar_chart(const std::string& title, const std::vector<std::string>& categories,
                  const std::string& ylabel, const std::vector<Series>& series, int width, int height) {
  const size_t n = categories.size();
  auto chart = make_chart(title, "", ylabel, series.size() > 1 || (series.size() == 1 && !series[0].name.empty()));
  std::vector<double> index(n);
  for (size_t i = 0; i < n; ++i) index[i] = double(i);
  for (size_t i = 0; i < series.size(); ++i) {
    const Series& s = series[i];
    if (s.y.size() != n || (!s.x.empty() && s.x.size() != n))
      throw std::invalid_argument("bar_chart: series \"" + s.name + "\" needs one value per category (" +
                                  std::to_string(n) + "), has " + std::to_string(s.y.size()));
    auto table = Ptr<vtkTable>::New();
    table->AddColumn(column("category", s.x.empty() ? index : s.x));
    table->AddColumn(column(s.name.empty() ? "series" : s.name.c_str(), s.y));
    auto* plot = vtkPlotBar::SafeDownCast(chart->AddPlot(vtkChart::BAR));
    plot->SetInputData(table, 0, 1);
    const unsigned char* c = colour(i);
    plot->SetColor(c[0], c[1], c[2], 255);
    plot->SetLabel(s.name);
  }
  chart->SetBarWidthFraction(0.8f);
  // Category names as the ticks of the bottom axis, fixed to the groups.
  vtkAxis* x = chart->GetAxis(vtkAxis::BOTTOM);
  auto pos = column("pos", index);
  auto labels = Ptr<vtkStringArray>::New();
  for (const auto& name : categories) labels->InsertNextValue(name);
  x->SetCustomTickPositions(pos, labels);
  x->SetBehavior(vtkAxis::FIXED);
  x->SetRange(-0.6, n == 0 ? 0.6 : double(n) - 0.4);
  x->SetGridVisible(false);
  // Bars start at zero.
  double lo = 0, hi = 0;
  for (const auto& s : series)
    for (double v : s.y)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (hi == lo) hi = lo + 1;
  vtkAxis* y = chart->GetAxis(vtkAxis::LEFT);
  y->SetBehavior(vtkAxis::FIXED);
  const bool legend = chart->GetShowLegend();
  y->SetRange(lo, hi + (legend ? legend_room(series.size(), height) : 0.06) * (hi - lo));
  return draw(chart, width, height);
}

}  // namespace pushview::render
