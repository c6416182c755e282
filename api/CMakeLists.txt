# api: proto <-> core conversion (filled next)
