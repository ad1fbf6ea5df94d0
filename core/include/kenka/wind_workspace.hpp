// The scratch of the wind's steps (wind_step): the advection's buffers, the pressure
// projection's multigrid hierarchy and solver vectors, and the boundaries' lists of faces, each
// built for a grid and kept until the grid changes. Whoever steps a wind in a loop holds one
// (StepWorkspace holds one for a match); a workspace is used by one thread at a time. What it
// holds never changes a result: a fresh workspace gives the same bits, only slower.
#pragma once

#include "kenka/scratch.hpp"

namespace kenka {

namespace detail {
struct WindAdvectionWork;    // wind_advection.cpp
struct WindProjectionCache;  // wind_projection.cpp
struct WindBoundaryCache;    // wind_boundary.cpp
void free_scratch(WindAdvectionWork* p);
void free_scratch(WindProjectionCache* p);
void free_scratch(WindBoundaryCache* p);
}  // namespace detail

struct WindWorkspace {
  ScratchPtr<detail::WindAdvectionWork> advection;
  ScratchPtr<detail::WindProjectionCache> projection;
  ScratchPtr<detail::WindBoundaryCache> boundary;
};

}  // namespace kenka
