#pragma once

namespace obscura::cli {

int runRender(int argc, char** argv);
int runBench(int argc, char** argv);
int runInfo(int argc, char** argv);
int runKernel(int argc, char** argv);
int runGallery(int argc, char** argv);
int runDiff(int argc, char** argv);

}  // namespace obscura::cli
