// The library is built with hidden symbols (-fvisibility=hidden): only what is marked VSD_API —
// the public API declared in include/vsd/ — is exported from libvsd.so.
#pragma once

#define VSD_API __attribute__((visibility("default")))
