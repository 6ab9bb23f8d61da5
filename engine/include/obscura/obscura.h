#pragma once
// What a game or tool embedding Obscura needs: scenes and glTF loading, the
// frame renderer with its settings and camera, schedulers, status values.
// Image files are <obscura/image_io.h> (the optional "image" component).
#include "obscura/frame_renderer.h"
#include "obscura/gltf_loader.h"
#include "obscura/scene.h"
#include "obscura/scheduler.h"
#include "obscura/status.h"
#include "obscura/tbb_scheduler.h"
