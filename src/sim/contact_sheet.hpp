// Contact sheet of a set of scenes: one row per lighting (in the order of
// lighting_names(), others after), thumbnails of rgb.png labelled with the
// scene id and the target's visible fraction; the target's full outline is
// drawn thin in yellow. For the README and for eyeballing a dataset.
#pragma once

#include <string>
#include <vector>

namespace pushview::sim {

// scene_dirs: scene directories; writes out_file (.jpg or .png) atomically.
// Throws InputError naming a scene that cannot be read.
void write_contact_sheet(const std::vector<std::string>& scene_dirs, const std::string& out_file,
                         int thumb_width = 213);

}  // namespace pushview::sim
