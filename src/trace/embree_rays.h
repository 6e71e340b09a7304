// Embree's ray records filled from illum's rays, and what an occlusion query's result means:
// shared by TraceScene's queries and the path tracer's lean ones (internal to trace/).
#pragma once

#include "core/ray.h"

#include <embree3/rtcore.h>

#include <cmath>

namespace illum::trace {

/// One ray, for rtcIntersect1 (in an RTCRayHit) or rtcOccluded1.
inline RTCRay to_rtc(const Ray& ray, unsigned mask = 0xFFFFFFFFu) {
    RTCRay r;
    r.org_x = ray.origin.x, r.org_y = ray.origin.y, r.org_z = ray.origin.z;
    r.dir_x = ray.direction.x, r.dir_y = ray.direction.y, r.dir_z = ray.direction.z;
    r.tnear = ray.tmin;
    r.tfar = ray.tmax;
    r.time = 0.0f;
    r.mask = mask;
    r.id = 0;
    r.flags = 0;
    return r;
}

/// One ray with an empty hit record, for rtcIntersect1.
inline RTCRayHit to_rtc_hit(const Ray& ray) {
    RTCRayHit rh;
    rh.ray = to_rtc(ray);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

/// rays[0..count) (count <= 8) into the lanes of a packet; valid[i] = -1 for those lanes and 0
/// for the rest, which repeat ray 0 (so no lane holds garbage).
inline void to_rtc8(const Ray* rays, int count, unsigned mask, int* valid, RTCRay8& r8) {
    for (int i = 0; i < 8; ++i) {
        valid[i] = i < count ? -1 : 0;
        const Ray& r = rays[i < count ? i : 0];
        r8.org_x[i] = r.origin.x, r8.org_y[i] = r.origin.y, r8.org_z[i] = r.origin.z;
        r8.dir_x[i] = r.direction.x, r8.dir_y[i] = r.direction.y, r8.dir_z[i] = r.direction.z;
        r8.tnear[i] = r.tmin;
        r8.tfar[i] = r.tmax;
        r8.time[i] = 0.0f;
        r8.mask[i] = mask;
        r8.id[i] = 0;
        r8.flags[i] = 0;
    }
}

/// The same with empty hit records, for rtcIntersect8.
inline void to_rtc_hit8(const Ray* rays, int count, int* valid, RTCRayHit8& rh) {
    to_rtc8(rays, count, 0xFFFFFFFFu, valid, rh.ray);
    for (int i = 0; i < 8; ++i) {
        rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
}

/// rtcIntersect8 on rays[0..count) (count <= 8) as one coherent packet; the hits are in `rh`
/// (which must be 32-byte aligned), lanes past count untouched.
inline void rtc_intersect8(RTCScene scene, const Ray* rays, int count, RTCRayHit8& rh) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(32) int valid[8];
    to_rtc_hit8(rays, count, valid, rh);
    rtcIntersect8(valid, scene, &ctx, &rh);
}

/// Whether rtcOccluded found a hit: it sets tfar to -infinity.
inline bool rtc_occluded(float tfar) { return tfar < 0.0f && std::isinf(tfar); }

}  // namespace illum::trace
