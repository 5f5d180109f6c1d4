// Writes snapshots (World::save_state) of the fuzz_snapshot scene into a directory, as seeds:
// a fresh world, worlds after some steps, and worlds changed at run time (a spawned and a killed
// particle, a burst, an inactive emitter, an added force and plane, a moved plane), so that
// every part of the format holds something.
//   make_snapshot_corpus DIR
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tests/fuzz/snapshot_scene.h"

namespace {

bool write(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (file == nullptr)
        return false;
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
    return std::fclose(file) == 0 && ok;
}

void steps(gust::World<double>& world, int n) {
    for (int i = 0; i < n; ++i)
        (void)world.step();
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_snapshot_corpus DIR\n");
        return 2;
    }
    const std::string dir = argv[1];
    const gust::WorldDesc& desc = gust::fuzz::snapshot_scene();
    int written = 0;
    auto save = [&](const gust::World<double>& world, const char* name) {
        const std::vector<std::uint8_t> bytes = world.save_state();
        // A seed the snapshot check refuses would only teach the fuzzer the first bytes.
        if (!gust::World<double>::create(desc).value().load_state(bytes)) {
            std::fprintf(stderr, "make_snapshot_corpus: %s does not load back\n", name);
            std::exit(1);
        }
        if (!write(dir + "/" + name, bytes)) {
            std::fprintf(stderr, "make_snapshot_corpus: cannot write %s/%s\n", dir.c_str(), name);
            std::exit(1);
        }
        ++written;
    };

    auto world = gust::World<double>::create(desc).value();
    save(world, "fresh.snapshot");
    steps(world, 3);
    save(world, "step3.snapshot");
    steps(world, 40);
    save(world, "step43.snapshot");

    auto changed = gust::World<double>::create(desc).value();
    steps(changed, 10);
    (void)changed.spawn({.position = {0.2, 2.0, 0.0}, .velocity = {1.0, 0.0, 0.0}});
    (void)changed.kill(gust::ParticleId{2});
    changed.emit(gust::EmitterId{0}, 4);
    changed.set_emitter_active(gust::EmitterId{0}, false);
    (void)changed.add_force(gust::DragDesc{0.3});
    const gust::PlaneId wall =
        changed.add_plane({.point = {-1.0, 0.0, 0.0}, .normal = {1.0, 0.0, 0.0}});
    changed.set_plane(wall, {.point = {-1.0, 0.0, 0.0}, .normal = {1.0, 0.0, 0.0}},
                      {0.5, 0.0, 0.0});
    save(changed, "changed_pending.snapshot");  // the kill and the burst still pending
    steps(changed, 5);
    save(changed, "changed_step15.snapshot");

    std::printf("make_snapshot_corpus: %d snapshots in %s\n", written, dir.c_str());
    return 0;
}
