// The friendly 404 page: nothing to load (the layout's nav and the way back are plain links).
export {};
