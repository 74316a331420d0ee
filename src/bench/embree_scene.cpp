#include "bench/embree_scene.h"

#include "util/error.h"

#include <embree3/rtcore.h>

#include <cstring>
#include <mutex>
#include <string>

namespace isocut {

namespace {

std::mutex errorMutex;
std::string lastError;

void onError(void*, RTCError, const char* message)
{
    const std::lock_guard lock(errorMutex);
    lastError = message ? message : "unknown error";
}

RTCDevice device()
{
    static const RTCDevice d = [] {
        RTCDevice dev = rtcNewDevice(nullptr);
        if (!dev)
            throw Error("Embree: rtcNewDevice failed (error " +
                        std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
        rtcSetDeviceErrorFunction(dev, onError, nullptr);
        return dev;
    }();
    return d;
}

void check(const char* what)
{
    if (rtcGetDeviceError(device()) == RTC_ERROR_NONE) return;
    const std::lock_guard lock(errorMutex);
    throw Error(std::string("Embree: ") + what + ": " + lastError);
}

static_assert(sizeof(glm::vec3) == 12 && sizeof(std::array<std::uint32_t, 3>) == 12,
              "the mesh's arrays are copied into Embree's FLOAT3 / UINT3 buffers as they are");

}  // namespace

EmbreeScene::EmbreeScene(const TriangleMesh& mesh) : triangles_(mesh.triangles.size())
{
    RTCScene scene = rtcNewScene(device());
    check("rtcNewScene");
    try {
        // An empty mesh (a cut that keeps nothing) is an empty scene: Embree
        // refuses buffers of no items.
        if (!mesh.triangles.empty()) {
            RTCGeometry geom = rtcNewGeometry(device(), RTC_GEOMETRY_TYPE_TRIANGLE);
            check("rtcNewGeometry");
            rtcAttachGeometry(scene, geom);
            rtcReleaseGeometry(geom);  // the scene holds it now
            // Embree's own buffers (padded as its SIMD loads need), filled by copies.
            void* vertices = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12,
                                                     mesh.points.size());
            void* indices = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12,
                                                    mesh.triangles.size());
            check("rtcSetNewGeometryBuffer");
            std::memcpy(vertices, mesh.points.data(), mesh.points.size() * 12);
            std::memcpy(indices, mesh.triangles.data(), mesh.triangles.size() * 12);
            rtcCommitGeometry(geom);
            check("rtcCommitGeometry");
        }
        rtcCommitScene(scene);
        check("rtcCommitScene");
    } catch (...) {
        rtcReleaseScene(scene);
        throw;
    }
    scene_ = scene;
}

EmbreeScene::~EmbreeScene()
{
    if (scene_) rtcReleaseScene(static_cast<RTCScene>(scene_));
}

}  // namespace isocut
