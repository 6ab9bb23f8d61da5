#pragma once
// The procedural scenes of the AO evaluation corpus (scenes/ao-corpus/views.txt):
// interiors, CAD parts, open and kilometre-wide scenes, made to test SSAO on
// scales and shapes the defaults were not chosen on. `k` scales tessellation.
#include "obscura/scene.h"

namespace obscura::scenes {

Scene makeColonnadeScene(float k);
Scene makeStairwellScene(float k);
Scene makeHeatsinkScene(float k);
Scene makeBracketScene(float k);
Scene makeTabletopScene(float k);
Scene makeCorridorScene(float k);
Scene makeCityScene(float k);
Scene makeHarbourScene(float k);

}  // namespace obscura::scenes
