#pragma once

namespace obscura::cli {

int runRender(int argc, char** argv);
int runBatch(int argc, char** argv);
int runBench(int argc, char** argv);
int runInfo(int argc, char** argv);
int runKernel(int argc, char** argv);
int runGallery(int argc, char** argv);
int runDiff(int argc, char** argv);
int runView(int argc, char** argv);  // only when built with SDL2

}  // namespace obscura::cli
