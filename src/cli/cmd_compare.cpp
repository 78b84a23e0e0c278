// `pushview compare A B --out DIR`: two bench output directories side by
// side (src/report/compare.hpp) in DIR/compare.html, and the paired
// differences with their intervals on the console. Exit 2 when either has no
// readable metrics.json.
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "report/compare.hpp"

namespace pushview::cli {

void register_compare(CLI::App& app) {
  struct Opts {
    std::string a, b, out;
    bool no_plots = false;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("compare", "Compare two bench outputs side by side (compare.html)");
  sub->add_option("A", o->a, "First bench output directory (the reference)")->required();
  sub->add_option("B", o->b, "Second bench output directory")->required();
  sub->add_option("--out", o->out, "Output directory for compare.html")->required();
  sub->add_flag("--no-plots", o->no_plots, "Skip the VTK charts");
  sub->callback([o] {
    const BenchOutput a = read_bench_output(o->a), b = read_bench_output(o->b);
    const std::string path = write_compare(a, b, o->out, !o->no_plots);
    std::fputs(compare_text(a, b).c_str(), stdout);
    std::printf("compare: wrote %s\n", path.c_str());
  });
}

}  // namespace pushview::cli
