// The browser viewer (web/: three.js, uPlot and its own code), bundled at build
// time by esbuild and linked into the binary, so that wingman writes replay pages
// that open from disk with no network and no file beside them.
#pragma once

#include <string_view>

namespace wingman::io {

/// The minified viewer script, as built from web/ for this binary.
std::string_view ViewerBundle();

}  // namespace wingman::io
