// IdMap: particle id -> storage slot, O(1), allocation-free once sized. Internal.
//
// Ids grow without bound over a world's life (they are never reused), so a dense array indexed
// by id would grow with every spawn; the live particles are at most the capacity. The map is an
// open-addressing table with linear probing, at most half full, and backward-shift deletion
// (Knuth, TAOCP vol. 3, 6.4, Algorithm R), so a removal leaves no tombstone and lookups stay
// short however many spawns and deaths go by. EnTT's sparse set solves the same problem for
// dense ids; here the swap-removal updates the moved particle's entry (World::remove).
// Rejected: std::unordered_map, which allocates a node per insertion, inside the step.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace gust::detail {

class IdMap {
public:
    /// Room for `live` entries at once without growing; keeps the entries.
    void reserve(std::size_t live) {
        std::size_t size = 16;
        while (size < 2 * live)
            size *= 2;
        if (size <= keys_.size())
            return;
        std::vector<std::uint32_t> keys(size, kEmpty), slots(size, 0);
        keys.swap(keys_);
        slots.swap(slots_);
        mask_ = size - 1;
        count_ = 0;
        for (std::size_t i = 0; i < keys.size(); ++i) {
            if (keys[i] != kEmpty)
                set(keys[i], slots[i]);
        }
    }

    void clear() {
        std::fill(keys_.begin(), keys_.end(), kEmpty);
        count_ = 0;
    }

    /// Inserts id or moves it to `slot` (keeping its mark). slot < 2^31.
    void set(std::uint32_t id, std::uint32_t slot) {
        std::size_t i = home(id);
        while (keys_[i] != kEmpty && keys_[i] != id)
            i = (i + 1) & mask_;
        if (keys_[i] == kEmpty) {
            ++count_;
            slots_[i] = 0;
        }
        keys_[i] = id;
        slots_[i] = (slots_[i] & kMark) | slot;
    }

    std::optional<std::uint32_t> find(std::uint32_t id) const {
        const std::size_t i = index(id);
        if (i == kAbsent)
            return std::nullopt;
        return slots_[i] & ~kMark;
    }

    /// A flag per entry (World::kill marks a particle that is to be removed).
    void mark(std::uint32_t id) {
        if (const std::size_t i = index(id); i != kAbsent)
            slots_[i] |= kMark;
    }
    bool marked(std::uint32_t id) const {
        const std::size_t i = index(id);
        return i != kAbsent && (slots_[i] & kMark) != 0;
    }

    void erase(std::uint32_t id) {
        if (keys_.empty())
            return;
        std::size_t i = home(id);
        while (keys_[i] != id) {
            if (keys_[i] == kEmpty)
                return;
            i = (i + 1) & mask_;
        }
        // Backward shift: move every later entry of the probe run that may sit in the hole.
        for (std::size_t j = (i + 1) & mask_; keys_[j] != kEmpty; j = (j + 1) & mask_) {
            const std::size_t want = home(keys_[j]);
            // Entry j may move to the hole i unless its home lies cyclically in (i, j].
            const bool stays = i <= j ? (i < want && want <= j) : (i < want || want <= j);
            if (!stays) {
                keys_[i] = keys_[j];
                slots_[i] = slots_[j];
                i = j;
            }
        }
        keys_[i] = kEmpty;
        --count_;
    }

    std::size_t size() const { return count_; }

private:
    static constexpr std::uint32_t kEmpty = 0xffffffffu;  // ParticleId::kNone, never stored
    static constexpr std::uint32_t kMark = 0x80000000u;
    static constexpr std::size_t kAbsent = ~std::size_t(0);

    std::size_t index(std::uint32_t id) const {
        if (keys_.empty())
            return kAbsent;
        for (std::size_t i = home(id);; i = (i + 1) & mask_) {
            if (keys_[i] == id)
                return i;
            if (keys_[i] == kEmpty)
                return kAbsent;
        }
    }
    std::size_t home(std::uint32_t id) const {
        // Fibonacci hashing: ids are sequential, the multiply spreads them over the table.
        return std::size_t((std::uint64_t(id) * 0x9e3779b97f4a7c15ULL) >> 32) & mask_;
    }
    std::vector<std::uint32_t> keys_, slots_;
    std::size_t mask_ = 0;
    std::size_t count_ = 0;
};

}  // namespace gust::detail
