// The backends' factories, called by create_context (gl_context.cpp). Internal.
#pragma once

#include <memory>

#include "engine/render/gl_context.h"

namespace gust::render {

/// Backend::Egl and Backend::EglDevice (gl_context_egl.cpp).
Result<std::unique_ptr<GlContext>> create_egl_surfaceless_context(const ContextOptions& options);
Result<std::unique_ptr<GlContext>> create_egl_device_context(const ContextOptions& options);

/// Backend::OsMesa (gl_context_osmesa.cpp); fails with "not built" when GUST_WITH_OSMESA is off.
Result<std::unique_ptr<GlContext>> create_osmesa_context(const ContextOptions& options);

/// Backend::Sdl (gl_context_sdl.cpp); fails with "not built" when GUST_WITH_SDL is off.
Result<std::unique_ptr<GlContext>> create_sdl_context(const ContextOptions& options);

}  // namespace gust::render
