// Sec. IV-B, speed: inference latency of the U-Net per 56x56 ROI, by width
// and thread count (a small measurement program, not part of the pipeline).
//   bench_unet [--widths 32,16,8] [--threads 1,2] [--iters 60] [--warmup 10]
//              [--roi 124] [--weights models/x.pt ...] [--nchw]
// Prints, per net, the parameter count and the median (and min) ms of the
// forward pass alone and of the whole complete() call on a ROI of --roi px.
// Nets given by --weights are loaded; --widths nets are randomly initialised
// (the latency does not depend on the weights' values).
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "learn/unet_completion.hpp"

namespace {
std::vector<int> ints(const std::string& s) {
  std::vector<int> v;
  std::stringstream ss(s);
  std::string tok;
  while (std::getline(ss, tok, ',')) v.push_back(std::atoi(tok.c_str()));
  return v;
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<int> widths{32, 16, 8}, threads{1, 2};
  std::vector<std::string> weights;
  int iters = 60, warmup = 10, roi = 124;
  bool nchw = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) { std::fprintf(stderr, "bench_unet: %s needs a value\n", a.c_str()); std::exit(2); }
      return argv[++i];
    };
    if (a == "--widths") widths = ints(next());
    else if (a == "--threads") threads = ints(next());
    else if (a == "--iters") iters = std::atoi(next().c_str());
    else if (a == "--warmup") warmup = std::atoi(next().c_str());
    else if (a == "--roi") roi = std::atoi(next().c_str());
    else if (a == "--nchw") nchw = true;
    else if (a == "--weights") { weights.push_back(next()); if (widths == std::vector<int>{32, 16, 8}) widths.clear(); }
    else { std::fprintf(stderr, "usage: bench_unet [--widths 32,16,8] [--threads 1,2] [--iters N] [--warmup N] [--roi PX] [--weights F.pt]... [--nchw]\n"); return 2; }
  }
  using pushview::learn::UNetCompletion;
  std::vector<std::pair<std::string, std::unique_ptr<UNetCompletion>>> nets;
  for (int w : widths) nets.emplace_back("random", UNetCompletion::create(w, 1));
  for (const auto& f : weights) nets.emplace_back(f, UNetCompletion::load(f, 0));
  for (auto& n : nets) n.second->set_channels_last(!nchw);
  std::printf("layout: %s\n", nchw ? "NCHW" : "channels-last (NHWC)");
  std::printf("%-6s %-10s %-8s %-22s %-22s %s\n", "width", "params", "threads", "forward ms (med/min)",
              "complete ms (med/min)", "net");
  for (auto& [label, net] : nets)
    for (int t : threads) {
      const auto f = pushview::learn::measure_forward_latency(*net, t, warmup, iters);
      const auto c = pushview::learn::measure_complete_latency(*net, t, roi, warmup, iters);
      std::printf("%-6d %-10lld %-8d %8.2f / %-11.2f %8.2f / %-11.2f %s\n", net->width(),
                  static_cast<long long>(net->parameter_count()), t, f.median_ms, f.min_ms, c.median_ms,
                  c.min_ms, label.c_str());
      std::fflush(stdout);
    }
  return 0;
}
