# Sourced by the scripts: the repository root, and OSC_SHARED defaulting to ../shared when present.
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
if [ -z "${OSC_SHARED:-}" ] && [ -d "$repo/../shared" ]; then
    OSC_SHARED="$(cd "$repo/../shared" && pwd)"
    export OSC_SHARED
fi
