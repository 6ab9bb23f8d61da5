#pragma once
// Shared by the fuzz targets: the input as a file the loader can open (a .glb
// when it starts with GLB's magic, else .gltf), in a folder of this process.
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace obscura::fuzz {

inline std::string writeInput(const uint8_t* data, size_t size) {
    static const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("obscura-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const std::filesystem::path p = dir / (glb ? "input.glb" : "input.gltf");
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return p.string();
}

}  // namespace obscura::fuzz
