# Runs `obscura render` the way the README does (at a small size) and checks
# that it exits 0, prints the output path and timings, and writes a PNG.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${OBSCURA} render default -o ${OUT}/default.png --width 320 --height 180 --detail 0.25
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "obscura render failed (${rc}): ${out} ${err}")
endif()
if(NOT out MATCHES "wrote .*default.png" OR NOT out MATCHES "timings \\(ms")
  message(FATAL_ERROR "unexpected output: ${out}")
endif()
file(READ ${OUT}/default.png magic LIMIT 8 HEX)
if(NOT magic STREQUAL "89504e470d0a1a0a")
  message(FATAL_ERROR "not a PNG: ${magic}")
endif()
# Bad usage exits 2, an unknown scene exits 3, an unwritable output exits 4.
execute_process(COMMAND ${OBSCURA} render --width 0 RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "--width 0 should exit 2, got ${rc}")
endif()
# A command's own option says what it expected, with the value it got.
execute_process(COMMAND ${OBSCURA} render triangle --frames -1 RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--frames: expected an integer in \\[1, 4096\\], got '-1'")
  message(FATAL_ERROR "--frames -1 should exit 2 and name the range (${rc}): ${err}")
endif()
execute_process(COMMAND ${OBSCURA} render no-such-scene RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL 3)
  message(FATAL_ERROR "unknown scene should exit 3, got ${rc}")
endif()
execute_process(COMMAND ${OBSCURA} render triangle -o ${OUT}/missing-dir/x.png RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL 4)
  message(FATAL_ERROR "unwritable output should exit 4, got ${rc}")
endif()
# `obscura bench` prints one BENCH line per stage; --compare prints both configurations' medians
# and refuses options that would change the scene.
execute_process(COMMAND ${OBSCURA} bench triangle --width 64 --height 48 --frames 2 --warmup 0
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "BENCH scene=triangle stage=gbuffer" OR NOT out MATCHES "BENCH scene=triangle stage=frame")
  message(FATAL_ERROR "obscura bench (${rc}): ${out} ${err}")
endif()
execute_process(COMMAND ${OBSCURA} bench triangle --width 64 --height 48 --frames 2 --warmup 0 --compare "--no-ao --blur-stride 3"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "BENCHCMP scene=triangle stage=frame a_median_ms=[0-9.]+ b_median_ms=[0-9.]+")
  message(FATAL_ERROR "obscura bench --compare (${rc}): ${out} ${err}")
endif()
execute_process(COMMAND ${OBSCURA} bench triangle --frames 2 --warmup 0 --compare "--detail 2" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "--compare changing the scene should exit 2, got ${rc}")
endif()
# A file whose geometry lies near 1e20: the camera framing its bounds cannot be
# built in float. That is bad input (3) naming the file, not bad usage, and
# flags that give a camera render it.
file(WRITE ${OUT}/far.gltf [=[{"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 1e+20], "max": [1e+20, 1e+20, 1e+20]}],
 "bufferViews": [{"buffer": 0, "byteLength": 36}],
 "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,AAAAAAAAAADseK1g7HitYAAAAADseK1gAAAAAOx4rWDseK1g"}]}]=])
execute_process(COMMAND ${OBSCURA} render ${OUT}/far.gltf -o ${OUT}/far.png --width 32 --height 24
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 3 OR NOT err MATCHES "far.gltf: no usable camera from the scene" OR EXISTS ${OUT}/far.png)
  message(FATAL_ERROR "a scene too far out to frame should exit 3 naming the file (${rc}): ${err}")
endif()
execute_process(COMMAND ${OBSCURA} render ${OUT}/far.gltf -o ${OUT}/far.png --width 32 --height 24
                        --eye 0,0,0 --target 0,0,1 --near 1 --far 10
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${OUT}/far.png)
  message(FATAL_ERROR "flags giving the camera should render the far scene (${rc}): ${err}")
endif()
# --hash-only prints the hash lines --hash prints, and writes nothing (not even the AOVs).
execute_process(COMMAND ${OBSCURA} render sphere-plane -o ${OUT}/hashed.png --width 48 --height 32 --aov depth,instance --hash
                RESULT_VARIABLE rc OUTPUT_VARIABLE written ERROR_QUIET)
execute_process(COMMAND ${OBSCURA} render sphere-plane -o ${OUT}/hash-only.png --width 48 --height 32 --aov depth,instance --hash-only
                RESULT_VARIABLE rc2 OUTPUT_VARIABLE hashed ERROR_QUIET)
string(REGEX MATCHALL "hash [^\n]*" written_hashes "${written}")
string(REGEX MATCHALL "hash [^\n]*" hashed_hashes "${hashed}")
file(GLOB hash_only_files ${OUT}/hash-only*)
list(LENGTH written_hashes n)
if(NOT rc EQUAL 0 OR NOT rc2 EQUAL 0 OR NOT n EQUAL 3 OR NOT written_hashes STREQUAL hashed_hashes OR hash_only_files)
  message(FATAL_ERROR "--hash-only should print --hash's ${n} lines and write nothing (${rc}, ${rc2}): ${hashed} files: ${hash_only_files}")
endif()
