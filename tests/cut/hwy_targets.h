// Runs a test body on every SIMD target Highway compiled a kernel for and
// this CPU supports, with dispatch forced to each in turn.
#pragma once

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <cstdint>
#include <string>
#include <vector>

namespace isocut::testing {

// current: the kernel's own report of the target it dispatches to, checked
// against the forced one so the body really runs that instantiation. Returns
// the targets' names.
template <class Body> std::vector<std::string> forEachTarget(const char* (*current)(), Body body)
{
    std::vector<std::string> names;
    for (const std::int64_t target : hwy::SupportedAndGeneratedTargets()) {
        hwy::SetSupportedTargetsForTest(target);
        const std::string name = hwy::TargetName(target);
        EXPECT_EQ(current(), name);
        names.push_back(name);
        SCOPED_TRACE("target " + name);
        body();
    }
    hwy::SetSupportedTargetsForTest(0);
    return names;
}

}  // namespace isocut::testing
