// brume/brume.hpp - umbrella header: every brume kernel.
#pragma once

#include "camera.hpp"
#include "emission.hpp"
#include "fog.hpp"
#include "geometry.hpp"
#include "grid.hpp"
#include "homogeneous.hpp"
#include "kernel.hpp"
#include "kernels.hpp"
#include "march.hpp"
#include "math.hpp"
#include "medium.hpp"
#include "noise.hpp"
#include "phase.hpp"
#include "transmittance.hpp"
