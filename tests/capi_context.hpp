// A C API context for a test: created with the default allocator (or adopted), destroyed when
// the test leaves its scope, so that a failed REQUIRE leaks nothing.
#pragma once
#include <doctest/doctest.h>

#include "crossblock.h"

namespace cbtest {

struct CapiContext {
    cb_context* ctx = nullptr;
    CapiContext() { REQUIRE(cb_context_create(nullptr, nullptr, nullptr, &ctx) == CB_OK); }
    explicit CapiContext(cb_context* c) : ctx(c) {}
    ~CapiContext() { cb_context_destroy(ctx); }
    CapiContext(const CapiContext&) = delete;
    CapiContext& operator=(const CapiContext&) = delete;
    operator cb_context*() const { return ctx; }
};

}  // namespace cbtest
