// oba's public API (docs/library.md): build a scene in code or load a scene
// file, simulate it frame by frame, read and write its state, save
// checkpoints and write the outputs `oba run` writes. Link oba::oba
// (find_package(oba CONFIG)) or use pkg-config's oba.
#pragma once

#include "oba/api/scene.h"       // oba::Scene and the definitions it is built from
#include "oba/api/simulation.h"  // oba::Simulation, BodyState, ContactPoint, FrameStats
#include "oba/api/version.h"     // oba::version(), OBA_VERSION_*
