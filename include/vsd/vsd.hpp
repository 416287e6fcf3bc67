// The whole public API.
#pragma once

#include "vsd/algorithm.hpp"
#include "vsd/camera.hpp"
#include "vsd/error.hpp"
#include "vsd/frame.hpp"
#include "vsd/io.hpp"
#include "vsd/occlusion.hpp"
#include "vsd/query.hpp"
#include "vsd/scene.hpp"
#include "vsd/shade.hpp"
