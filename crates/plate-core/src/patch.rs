//! patch (being written).
