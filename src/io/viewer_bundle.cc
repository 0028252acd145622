#include "io/viewer_bundle.h"

#ifndef WINGMAN_VIEWER_BUNDLE
#error "WINGMAN_VIEWER_BUNDLE must name the bundled viewer script (CMake sets it)"
#endif

// The assembler copies the bundle's bytes into read-only data: no generated source,
// no multi-megabyte array for the compiler to parse.
asm(".section .rodata\n"
    ".balign 16\n"
    ".globl wingman_viewer_bundle_begin\n"
    ".hidden wingman_viewer_bundle_begin\n"
    ".globl wingman_viewer_bundle_end\n"
    ".hidden wingman_viewer_bundle_end\n"
    "wingman_viewer_bundle_begin:\n"
    ".incbin \"" WINGMAN_VIEWER_BUNDLE
    "\"\n"
    "wingman_viewer_bundle_end:\n"
    ".byte 0\n"
    ".previous\n");

extern "C" const char wingman_viewer_bundle_begin[];
extern "C" const char wingman_viewer_bundle_end[];

namespace wingman::io {

std::string_view ViewerBundle() {
  return {wingman_viewer_bundle_begin,
          static_cast<std::size_t>(wingman_viewer_bundle_end - wingman_viewer_bundle_begin)};
}

}  // namespace wingman::io
