# libtorqueskin_render: pictures (Embree ray casting, OpenImageIO output, labels, plots). Linked only
# into torqueskin-preview, so the main CLI never loads OpenImageIO's ~260 shared libraries.
file(GLOB TSK_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(torqueskin_render STATIC ${TSK_RENDER_SOURCES})
target_include_directories(torqueskin_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(torqueskin_render PUBLIC torqueskin PRIVATE embree OpenImageIO::OpenImageIO)
