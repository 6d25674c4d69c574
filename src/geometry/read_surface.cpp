// The surface readers by format (design §9); the caller chooses the format from the extension.
#include "geometry/triangle_soup.hpp"

namespace crossblock {

void read_surface(TriangleSoup& soup, SurfaceFormat format, const char* data, std::size_t length) {
    switch (format) {
    case SurfaceFormat::obj: return read_obj(soup, data, length);
    case SurfaceFormat::off: return read_off(soup, data, length);
    case SurfaceFormat::ply: return read_ply(soup, data, length);
    case SurfaceFormat::stl: return read_stl(soup, data, length);
    case SurfaceFormat::msh: return read_msh(soup, data, length);
    }
}

}  // namespace crossblock
